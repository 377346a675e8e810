# The `shoal` CLI as a static binary in an empty image, to run trial shards on any container engine
# (Kubernetes: k8s-trials.yaml; Docker or Podman by hand; Slurm sites with Apptainer: slurm-trials.sh).
#
#   docker build -f deploy/Dockerfile -t shoal .
#   docker run --rm shoal trials --preset paper --seeds 1000 --shard 1/4 --format jsonl > s1.jsonl
#
# Stage 1 builds against musl, so the binary needs no libc at run time; stage 2 holds nothing else.
FROM rust:1-slim AS build
RUN rustup target add x86_64-unknown-linux-musl && apt-get update \
 && apt-get install -y --no-install-recommends musl-tools && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY Cargo.toml Cargo.lock ./
COPY src ./src
COPY benches ./benches
COPY xtask ./xtask
COPY .cargo ./.cargo
RUN cargo build --release --locked --bin shoal --target x86_64-unknown-linux-musl \
 && cp target/x86_64-unknown-linux-musl/release/shoal /shoal

FROM scratch
COPY --from=build /shoal /shoal
ENTRYPOINT ["/shoal"]
