#!/usr/bin/env bash
# Installs illum's GL library beside Mesa, for both of the usual ways of picking it
# (docs/window-systems.md):
#
#   scripts/install-illum-gl.sh [--lib FILE] [PREFIX]     # PREFIX defaults to /usr/local
#
# - PREFIX/lib/illum-gl holds the library under every name it answers to (libGL.so.1,
#   libOpenGL.so.0, libEGL.so.1, libOSMesa.so.8, libGLU.so.1, libglut.so.3, and the unversioned
#   names a linker looks for): `LD_LIBRARY_PATH=PREFIX/lib/illum-gl program` runs a program on
#   illum alone, whatever it links (GL, GLX, EGL, OSMesa, GLU, GLUT).
# - PREFIX/lib/illum-gl/glvnd holds libglvnd's vendor names, libGLX_illum.so.0 and
#   libEGL_illum.so.0, and PREFIX/share/glvnd/egl_vendor.d/50_illum.json names the EGL one: the
#   system's libGL and libEGL (glvnd's dispatchers) then hand a program to illum when asked, and
#   to Mesa otherwise. GLX: `__GLX_VENDOR_LIBRARY_NAME=illum
#   LD_LIBRARY_PATH=PREFIX/lib/illum-gl/glvnd program`; EGL:
#   `__EGL_VENDOR_LIBRARY_FILENAMES=PREFIX/share/glvnd/egl_vendor.d/50_illum.json program`.
#
# The library installed is FILE (a libillum_gl.so), or else the release build, which this
# script makes (`cargo build --release -p illum-gl`). Files are copied, not linked, so that the
# install outlives the build folder; each is written under a temporary name and renamed, so a
# program starting meanwhile sees the old library or the new, never half of one. The EGL vendor
# file is not put into /usr/share or /etc, where glvnd would offer illum to every EGL program.
# Root is needed only where PREFIX is not writable.
set -euo pipefail
cd "$(dirname "$0")/.."

lib=''
prefix=/usr/local
while [ $# -gt 0 ]; do
    case $1 in
        --lib) lib=${2:?--lib needs a file}; shift ;;
        -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
        -*) echo "install-illum-gl: unknown option $1" >&2; exit 2 ;;
        *) prefix=$1 ;;
    esac
    shift
done
if [ -z "$lib" ]; then
    cargo build --release --locked -p illum-gl >&2
    target=$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')
    lib=$target/release/libillum_gl.so
fi
[ -f "$lib" ] || { echo "install-illum-gl: $lib: no such file" >&2; exit 1; }
prefix=$(realpath -m "$prefix")
dir=$prefix/lib/illum-gl
vendor_dir=$prefix/share/glvnd/egl_vendor.d
mkdir -p "$dir/glvnd" "$vendor_dir"

# Writes $2 (a file or, with -l, a link target) to $1 under a temporary name, then renames it.
put() {
    local dest=$1 tmp
    tmp=$(dirname "$dest")/.$(basename "$dest").$$
    if [ "$2" = -l ]; then ln -sfn "$3" "$tmp"; else install -m 0755 "$2" "$tmp"; fi
    mv -fT "$tmp" "$dest"
}
put "$dir/libillum_gl.so" "$lib"
for name in libGL.so.1 libGL.so libOpenGL.so.0 libEGL.so.1 libEGL.so libOSMesa.so.8 libOSMesa.so \
    libGLU.so.1 libGLU.so libglut.so.3 libglut.so.3.12 libglut.so; do
    put "$dir/$name" -l libillum_gl.so
done
for name in libGLX_illum.so.0 libEGL_illum.so.0; do
    put "$dir/glvnd/$name" -l ../libillum_gl.so
done
json=$(mktemp "$vendor_dir/.50_illum.json.XXXXXX")
printf '{\n    "file_format_version": "1.0.0",\n    "ICD": { "library_path": "%s" }\n}\n' \
    "$dir/glvnd/libEGL_illum.so.0" > "$json"
chmod 0644 "$json"
mv -f "$json" "$vendor_dir/50_illum.json"

cat <<MSG
install-illum-gl: installed $lib as $dir/libillum_gl.so
  illum alone:   LD_LIBRARY_PATH=$dir program
  glvnd, GLX:    __GLX_VENDOR_LIBRARY_NAME=illum LD_LIBRARY_PATH=$dir/glvnd program
  glvnd, EGL:    __EGL_VENDOR_LIBRARY_FILENAMES=$vendor_dir/50_illum.json program
MSG
