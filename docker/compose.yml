# docker compose -f docker/compose.yml up --build
services:
  pitwall:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: pitwall:latest
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - pitwall-data:/var/lib/pitwall
    environment:
      # Digests of accepted bearer tokens, one per line (pitwall-server --hash-token).
      # PITWALL_TOKEN_FILE: /var/lib/pitwall/tokens.txt
      PITWALL_WORKERS: "2"
    stop_grace_period: 30s
    restart: unless-stopped
volumes:
  pitwall-data:
