#!/usr/bin/env bash
# Installs the Debian 12 packages Marionette needs to build, run, test and package.
# Idempotent: packages already present are left alone. Needs root (or sudo).
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config ccache git
  # engine: linear algebra, XML, JSON; urdfdom is the reference the URDF reader is tested against
  libeigen3-dev libtinyxml2-dev liburdfdom-dev liburdfdom-headers-dev nlohmann-json3-dev
  # engine: self-collision distances and convex hulls
  libfcl-dev libqhull-dev
  # engine: ROS 2 trajectory YAML import
  libyaml-cpp-dev
  # ui: Qt 6 widgets and OpenGL, meshes, headless GL
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev libgl-dev libassimp-dev
  libosmesa6-dev python3-glad
  # benchmarks and their peer (Orocos KDL)
  libbenchmark-dev liborocos-kdl-dev libkdl-parser-dev
  # headless runs and screenshots, packaging checks
  xvfb xauth appstream desktop-file-utils dpkg-dev file
  # the scripted walk through the editor (scripts/walkthrough.sh): mouse and keys, screenshots
  xdotool imagemagick
  # start-up and scale timings of marionette-cli (scripts/bench-cli.sh)
  hyperfine
  # the editor screenshot of the docs draws its text with a font fontconfig finds
  fonts-dejavu-core
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages are already installed."
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-deps: these packages are missing: ${missing[*]}" >&2
  echo "install-deps: run this script as root, or install them with: apt-get install ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
