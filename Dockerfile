# syntax=docker/dockerfile:1
# roadaudit: the headless batch audit service.
#
#   docker build -t roadaudit .
#   docker run -p 8080:8080 -v roadaudit-data:/data [-e ROADAUDIT_API_KEY=...] roadaudit
#
# Stage 1 builds the same binary CI builds (`cargo build --release --locked`, the whole
# workspace: the dvres engine and the service); stage 2 is a small Debian runtime with
# only that binary, curl for the health check, and CA certificates. The build reads
# .cargo/config.toml: the binary needs an x86-64-v3 CPU (AVX2, FMA) to run.

FROM rust:1.95-slim AS builder
WORKDIR /src
COPY . .
# BuildKit caches keep the registry and the compiled dependencies across builds; the
# binary is copied out of the cached target dir within the same step.
RUN --mount=type=cache,target=/usr/local/cargo/registry \
    --mount=type=cache,target=/src/target \
    cargo build --release --locked --bin roadaudit \
 && cp target/release/roadaudit /usr/local/bin/roadaudit \
 && strip /usr/local/bin/roadaudit

FROM debian:bookworm-slim AS runtime
RUN apt-get update \
 && apt-get install -y --no-install-recommends ca-certificates curl \
 && rm -rf /var/lib/apt/lists/* \
 && groupadd --system --gid 10001 roadaudit \
 && useradd --system --uid 10001 --gid roadaudit --home-dir /data --shell /usr/sbin/nologin roadaudit \
 && mkdir -p /data \
 && chown roadaudit:roadaudit /data
COPY --from=builder /usr/local/bin/roadaudit /usr/local/bin/roadaudit
USER roadaudit:roadaudit
WORKDIR /data
VOLUME ["/data"]
ENV ROADAUDIT_BIND=0.0.0.0:8080 \
    ROADAUDIT_DATABASE_URL=sqlite:///data/roadaudit.db \
    RUST_LOG=info
EXPOSE 8080
# SIGTERM (docker stop) shuts down gracefully; running audits resume at the next start.
STOPSIGNAL SIGTERM
HEALTHCHECK --interval=30s --timeout=3s --start-period=10s --retries=3 \
  CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
CMD ["roadaudit", "serve", "--bind", "0.0.0.0:8080", "--database", "sqlite:///data/roadaudit.db"]
