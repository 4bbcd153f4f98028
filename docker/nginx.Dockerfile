# The reverse proxy in front of pitwall-server: Debian's nginx with docker/nginx-pitwall.conf.
# docker build -f docker/nginx.Dockerfile -t pitwall-proxy .
FROM debian:12-slim
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends nginx-light \
 && rm -rf /var/lib/apt/lists/*
COPY docker/nginx.conf /etc/nginx/nginx.conf
COPY docker/nginx-pitwall.conf /etc/nginx/pitwall.conf
EXPOSE 8080
CMD ["nginx", "-g", "daemon off;"]
