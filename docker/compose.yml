# docker compose -f docker/compose.yml up --build
# The server is reached only through the proxy (docs/server.md: the embedded server is for
# loopback). Publish the proxy wider than 127.0.0.1 only with tokens configured.
services:
  pitwall:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: pitwall:latest
    expose:
      - "8080"
    volumes:
      - pitwall-data:/var/lib/pitwall
    environment:
      # Digests of accepted bearer tokens, one per line (pitwall-server --hash-token).
      # PITWALL_TOKEN_FILE: /var/lib/pitwall/tokens.txt
      PITWALL_WORKERS: "2"
      # The names clients use for the proxy (its Host header), besides localhost/127.0.0.1.
      # PITWALL_ALLOWED_HOSTS: pitwall.team.example
    stop_grace_period: 30s
    restart: unless-stopped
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
  pitwall-data:
