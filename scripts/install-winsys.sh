#!/usr/bin/env bash
# Installs what the window-system tests (crates/gl/tests/winsys.rs) and the piglit comparison
# (scripts/piglit.sh) need beyond scripts/install-mesa.sh: glxgears and glxinfo (mesa-utils), xwd
# (x11-apps), the GLX, EGL and Xlib headers, and piglit itself. Idempotent; apt needs root (or
# sudo) on Debian 12.
set -euo pipefail

exec "$(dirname "$0")/apt-install.sh" install-winsys mesa-utils x11-apps libgl-dev libegl-dev libx11-dev \
    libosmesa6-dev freeglut3-dev xvfb piglit
