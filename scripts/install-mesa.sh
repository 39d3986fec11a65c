#!/usr/bin/env bash
# Install what bench/mesa needs to run OpenGL 1.x programs headless on Mesa's software
# rasterizers (llvmpipe, softpipe): the Mesa DRI drivers, GL/GLU/GLUT headers, Xvfb, a C
# compiler and make. Idempotent: packages already present are not reinstalled and apt's
# package lists are fetched only when something is missing. Needs root (or sudo) on Debian 12.
set -euo pipefail

packages=(
    libgl1-mesa-dri     # llvmpipe and softpipe (swrast_dri.so)
    libgl1-mesa-dev     # GL/gl.h, libGL.so
    libglu1-mesa-dev    # GL/glu.h: gluPerspective, gluLookAt
    freeglut3-dev       # GL/freeglut.h: the window under Xvfb
    libosmesa6          # off-screen Mesa (gallium, llvmpipe), an alternative to Xvfb
    libosmesa6-dev      # GL/osmesa.h
    xvfb                # the headless X server
    xauth
    gcc
    make
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-mesa: all ${#packages[@]} packages already installed"
    exit 0
fi

sudo=()
if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "install-mesa: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
fi

echo "install-mesa: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-mesa: done"
