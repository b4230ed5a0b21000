# irpos in a container: irpos-service (simulator by default), irpos-can-bridge and the tools.
# Build from the repository root (the context must be the whole repo):
#   docker build -f docker/Dockerfile -t irpos .
#   podman build --pull=never --network host -f docker/Dockerfile -t irpos .   (DEVELOPERS.md)
# Two stages: the build stage has the whole toolchain (scripts/install-deps.sh, as CI), the
# runtime stage only the shared libraries the binaries load, listed below, and a non-root user.

# ---- build ---------------------------------------------------------------------------------
FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
# The dependency layer first and alone, so it is reused while install-deps.sh is unchanged.
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
# Tests are not built (they ran in CI on the same sources); warnings are still errors.
# --strip: no debug info in the image.
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIRPOS_WERROR=ON \
      -DIRPOS_BUILD_TESTS=OFF -DCMAKE_INSTALL_PREFIX=/opt/irpos \
 && cmake --build /build -j "$(nproc)" \
 && cmake --install /build --strip

# ---- runtime -------------------------------------------------------------------------------
FROM debian:bookworm-slim AS runtime
ENV DEBIAN_FRONTEND=noninteractive
# Exactly what the binaries link (readelf -d NEEDED of everything in /opt/irpos/bin, mapped to
# packages with dpkg -S); their own dependencies come with them. curl: the compose health check.
# The ldd check below fails the build when a binary needs a library missing from this list.
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 \
      libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406 libopencv-calib3d406 \
      libopencv-features2d406 libopencv-videoio406 \
      libyaml-cpp0.7 libspdlog1.10 libfmt9 libbenchmark1debian \
      curl ca-certificates \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/irpos /opt/irpos
RUN missing=$(for f in /opt/irpos/bin/*; do ldd "$f" | sed -n "s|^\s*\(.*not found\)|$f: \1|p"; done) \
 && if [ -n "$missing" ]; then echo "missing shared libraries:"; echo "$missing"; exit 1; fi
# The service user; `video` for a camera passed with --device (gid 44 on Debian hosts).
RUN useradd --system --uid 10001 --user-group --groups video --home-dir /var/lib/irpos \
      --create-home --shell /usr/sbin/nologin irpos
ENV PATH=/opt/irpos/bin:$PATH
USER irpos
WORKDIR /var/lib/irpos
# The dashboard (127.0.0.1 by default: with host networking, the host's loopback only).
EXPOSE 8080
ENTRYPOINT ["irpos-service"]
# Built-in simulator unless told otherwise (e.g. `-c /etc/irpos/irpos.yaml`, docker/compose.yaml).
CMD ["--source", "sim:figure_eight"]
