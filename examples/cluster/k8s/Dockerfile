# forcelab for cluster sweeps: build the workspace, keep the binary, its plugins and the
# bundled scenes. From the repository root:
#   docker build -f examples/cluster/k8s/Dockerfile -t registry.example.com/forcelab:latest .
#   docker push registry.example.com/forcelab:latest
FROM rust:1-bookworm AS build
# A C compiler for the C plugin and the bundled openh264 (what .ci/setup installs to build).
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends build-essential pkg-config \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cargo build --release --workspace --locked \
    && mkdir -p /opt/forcelab/bin \
    && cp target/release/forcelab target/release/lib*.so /opt/forcelab/bin/ \
    && cp -r scenes robots sweeps /opt/forcelab/

FROM debian:bookworm-slim
# tini as PID 1 passes SIGTERM on (to the process group with -g): the sweep then stops its
# runs at a tick, writes their outputs and its shard CSV, and --resume carries on from there.
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends tini \
    && rm -rf /var/lib/apt/lists/*
# No GPU or renderer is needed for sweeps (runs write log.csv, summary.json and plot.png);
# for --video add libegl1 libgl1 libgl1-mesa-dri mesa-vulkan-drivers libvulkan1.
COPY --from=build /opt/forcelab /opt/forcelab
# Plugins are found beside the binary; FORCELAB_PLUGIN_PATH adds directories before it.
ENV PATH=/opt/forcelab/bin:$PATH
WORKDIR /opt/forcelab
USER 1000:1000
ENTRYPOINT ["tini", "-g", "--"]
CMD ["forcelab", "--help"]
