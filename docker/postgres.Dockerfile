# PostgreSQL 15 from Debian 12 for docker/compose.yml (the project uses Debian packages only).
# docker build -f docker/postgres.Dockerfile -t pitwall-postgres .
FROM debian:12-slim
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends postgresql-15 \
 && rm -rf /var/lib/apt/lists/*
COPY docker/postgres-entrypoint.sh /usr/local/bin/postgres-entrypoint.sh
USER postgres
ENV PGDATA=/var/lib/postgresql/data
VOLUME /var/lib/postgresql/data
EXPOSE 5432
HEALTHCHECK --interval=10s --timeout=5s --retries=5 CMD pg_isready -h 127.0.0.1 -q || exit 1
# SIGINT is PostgreSQL's fast shutdown: open transactions roll back, committed ones stay.
STOPSIGNAL SIGINT
ENTRYPOINT ["/usr/local/bin/postgres-entrypoint.sh"]
