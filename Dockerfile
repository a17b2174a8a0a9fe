# cfplan HTTP service. Multi-stage: build with the Rust toolchain, run on a slim Debian.
# (No Docker engine runs on the development machines: this file is kept correct by reading.)
#
#   docker build -t cfplan .
#   docker run -p 8080:8080 -v cfplan-data:/data cfplan
#   # with a token for mutating requests:  -e CFPLAN_TOKEN=...

# The builder's Debian release matches the runtime image's, so the binary's glibc is there.
FROM rust:1-bookworm AS builder
WORKDIR /src
COPY Cargo.toml Cargo.lock ./
COPY src ./src
# Cargo.toml names the benches, and the CLI embeds the demo fixture.
COPY benches ./benches
COPY fixtures ./fixtures
RUN cargo build --release --locked --bin cfplan \
    && cp target/release/cfplan /usr/local/bin/cfplan

FROM debian:bookworm-slim
RUN apt-get update \
    && apt-get install -y --no-install-recommends curl ca-certificates \
    && rm -rf /var/lib/apt/lists/* \
    && groupadd --system --gid 10001 cfplan \
    && useradd --system --uid 10001 --gid cfplan --home-dir /data --shell /usr/sbin/nologin cfplan \
    && mkdir -p /data \
    && chown cfplan:cfplan /data
COPY --from=builder /usr/local/bin/cfplan /usr/local/bin/cfplan
USER cfplan:cfplan
WORKDIR /data
VOLUME ["/data"]
EXPOSE 8080
ENV RUST_LOG=info
HEALTHCHECK --interval=30s --timeout=3s --start-period=5s --retries=3 \
    CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
ENTRYPOINT ["cfplan"]
CMD ["serve", "--addr", "0.0.0.0:8080", "--db", "/data/cfplan.db"]
