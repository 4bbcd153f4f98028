# docker compose -f docker/compose.yml up --build
# PostgreSQL holds the queue, uploads and results; one API node serves HTTP behind the proxy and
# two worker nodes run the jobs (docs/deploy.md). The server is reached only through the proxy
# (docs/server.md: the embedded server is for loopback). Publish the proxy wider than 127.0.0.1
# only with tokens configured. Set PITWALL_PG_PASSWORD in the environment or an .env file.
# Every node is the same image; each has the build so that none of them tries to pull it.
x-pitwall-node: &pitwall-node
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: pitwall:latest
  depends_on:
    postgres:
      condition: service_healthy
  stop_grace_period: 30s
  restart: unless-stopped
services:
  postgres:
    build:
      context: ..
      dockerfile: docker/postgres.Dockerfile
    image: pitwall-postgres:latest
    expose:
      - "5432"
    volumes:
      - pitwall-postgres:/var/lib/postgresql/data
    environment:
      POSTGRES_USER: pitwall
      POSTGRES_DB: pitwall
      POSTGRES_PASSWORD: ${PITWALL_PG_PASSWORD:?set PITWALL_PG_PASSWORD}
    stop_grace_period: 30s
    restart: unless-stopped
  # The API node: the proxy's upstream `pitwall:8080` (docker/nginx-pitwall.conf).
  pitwall:
    <<: *pitwall-node
    expose:
      - "8080"
    environment:
      PITWALL_ROLE: api
      PITWALL_NODE_NAME: api-1
      PITWALL_DB: postgresql://pitwall:${PITWALL_PG_PASSWORD}@postgres:5432/pitwall
      # Digests of accepted bearer tokens, one per line (pitwall-server --hash-token).
      # PITWALL_TOKEN_FILE: /var/lib/pitwall/tokens.txt
      # The names clients use for the proxy (its Host header), besides localhost/127.0.0.1.
      # PITWALL_ALLOWED_HOSTS: pitwall.team.example
  worker-1:
    <<: *pitwall-node
    environment:
      PITWALL_ROLE: worker
      PITWALL_NODE_NAME: worker-1
      PITWALL_WORKERS: "2"
      PITWALL_DB: postgresql://pitwall:${PITWALL_PG_PASSWORD}@postgres:5432/pitwall
    healthcheck:
      disable: true  # no HTTP on a worker node; the image's check asks /healthz
  worker-2:
    <<: *pitwall-node
    environment:
      PITWALL_ROLE: worker
      PITWALL_NODE_NAME: worker-2
      PITWALL_WORKERS: "2"
      PITWALL_DB: postgresql://pitwall:${PITWALL_PG_PASSWORD}@postgres:5432/pitwall
    healthcheck:
      disable: true
  proxy:
    build:
      context: ..
      dockerfile: docker/nginx.Dockerfile
    image: pitwall-proxy:latest
    ports:
      - "127.0.0.1:8080:8080"
    depends_on:
      - pitwall
    restart: unless-stopped
volumes:
  pitwall-postgres:
