# The image the Kubernetes example runs: irad built from this repository on Debian 12, with
# lavapipe as its Vulkan device (a GPU node needs the vendor's Vulkan driver in the image instead).
#   docker build -f examples/kubernetes/Dockerfile -t irad:0.1.0 .
FROM debian:12
COPY . /src
RUN apt-get update \
    && grep -v '^#' /src/.ci/packages.txt | grep -v -e slurm-wlm -e munge -e libgtest-dev -e libbenchmark-dev \
       | xargs apt-get install -y --no-install-recommends \
    && rm -rf /var/lib/apt/lists/* \
    && cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DIRAD_BUILD_TESTS=OFF \
    && cmake --build /build --target irad \
    && install -m 0755 /build/bin/irad /usr/local/bin/irad \
    && rm -rf /build
ENTRYPOINT []
