# Pitwall: build stage, then a slim runtime image with pitwall-server, pitwall, mpc-curv and the
# web page. The build steps are the ones CI runs (tests/run.sh, Release half): the same install
# script and configure command, with the tests switched off, and a build of only the three
# targets the image ships; tests/docker/dockerfile_matches_ci.sh checks it.
#   docker build -f docker/Dockerfile -t pitwall .
#   docker run -p 8080:8080 -v pitwall-data:/var/lib/pitwall pitwall

FROM debian:12 AS build
WORKDIR /src
COPY docker/install-deps.sh docker/install-deps.sh
RUN docker/install-deps.sh
COPY . .
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPITWALL_BUILD_TESTS=OFF >/dev/null
RUN cmake --build build -j"$(nproc)" --target pitwall-server pitwall mpc-curv

FROM debian:12-slim AS runtime
COPY docker/install-deps.sh /tmp/install-deps.sh
RUN PITWALL_APT_CLEAN=1 /tmp/install-deps.sh --runtime && rm /tmp/install-deps.sh
COPY --from=build /src/build/bin/pitwall-server /src/build/bin/pitwall /src/build/bin/mpc-curv /usr/local/bin/
COPY --from=build /src/clients/web /usr/share/pitwall/web
RUN useradd --system --home-dir /var/lib/pitwall --create-home --shell /usr/sbin/nologin pitwall
USER pitwall
ENV PITWALL_HOST=0.0.0.0 \
    PITWALL_PORT=8080 \
    PITWALL_DATA_DIR=/var/lib/pitwall \
    PITWALL_WEB_ROOT=/usr/share/pitwall/web
VOLUME /var/lib/pitwall
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
  CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
# SIGTERM drains running jobs (10 s) and hands the rest back to the queue.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/pitwall-server"]
