#!/usr/bin/env bash
# Install what bench/mesa needs to run OpenGL 1.x programs headless on Mesa's software
# rasterizers (llvmpipe, softpipe): the Mesa DRI drivers, GL/GLU/GLUT headers, Xvfb, a C
# compiler and make. Idempotent (scripts/apt-install.sh). Needs root (or sudo) on Debian 12.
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

exec "$(dirname "$0")/apt-install.sh" install-mesa "${packages[@]}"
