# cfplan HTTP service. Multi-stage: build with the Rust toolchain, run on a slim Debian.
# (No Docker engine runs on the development machines: this file is kept correct by reading.)
#
#   docker build -t cfplan .
#   docker run -p 8080:8080 -v cfplan-data:/data cfplan
#   # with a token for mutating requests:  -e CFPLAN_TOKEN=...
#   # the fixtures are in the image:       docker run --rm cfplan plan /usr/share/cfplan/fixtures/cube_corner.json
#
# The base images are pinned to exact releases (the toolchain the repository is tested with,
# and a Debian point release); bump both together. For a bit-for-bit reproducible image, pin
# them by digest as well (`rust:1.95.0-slim-bookworm@sha256:…`).

# The builder's Debian release matches the runtime image's, so the binary's glibc is there.
FROM rust:1.95.0-slim-bookworm AS builder
WORKDIR /src
# A stripped binary without debug info (the repository's release profile keeps line tables
# for benchmarks and backtraces). Set before the dependency layer, so both builds agree.
ENV CARGO_PROFILE_RELEASE_STRIP=symbols \
    CARGO_PROFILE_RELEASE_DEBUG=false \
    CARGO_TERM_COLOR=never

# Dependency layer: build every dependency against placeholder sources, so that a change in
# src/ rebuilds only cfplan itself. Cargo.toml names the benches, so they get placeholders too.
COPY Cargo.toml Cargo.lock ./
RUN mkdir -p src benches \
    && echo 'fn main() {}' > src/main.rs \
    && echo '//! placeholder' > src/lib.rs \
    && for b in $(sed -n '/^\[\[bench\]\]/{n;s/^name = "\(.*\)"/\1/p}' Cargo.toml); do \
         echo 'fn main() {}' > "benches/$b.rs"; \
       done \
    && cargo build --release --locked --bin cfplan \
    && rm -rf src benches

COPY src ./src
COPY benches ./benches
# The CLI embeds fixture tasks and models.
COPY fixtures ./fixtures
# COPY keeps the context's timestamps, which may be older than the placeholders': touch, so
# cargo rebuilds cfplan from the real sources.
RUN touch src/main.rs src/lib.rs \
    && cargo build --release --locked --bin cfplan \
    && cp target/release/cfplan /usr/local/bin/cfplan

FROM debian:12.12-slim
RUN apt-get update \
    && apt-get install -y --no-install-recommends curl ca-certificates \
    && rm -rf /var/lib/apt/lists/* \
    && groupadd --system --gid 10001 cfplan \
    && useradd --system --uid 10001 --gid cfplan --home-dir /data --shell /usr/sbin/nologin cfplan \
    && mkdir -p /data \
    && chown cfplan:cfplan /data
COPY --from=builder /usr/local/bin/cfplan /usr/local/bin/cfplan
# Example tasks and models (fixtures/README.md), for `cfplan plan` / `cfplan simulate` and
# for POSTing to the service.
COPY --from=builder /src/fixtures /usr/share/cfplan/fixtures
USER cfplan:cfplan
WORKDIR /data
VOLUME ["/data"]
EXPOSE 8080
# Logs are plain text when stdout is not a terminal (as under `docker run` without -t).
ENV RUST_LOG=info
HEALTHCHECK --interval=30s --timeout=3s --start-period=5s --retries=3 \
    CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
ENTRYPOINT ["cfplan"]
CMD ["serve", "--addr", "0.0.0.0:8080", "--db", "/data/cfplan.db"]
