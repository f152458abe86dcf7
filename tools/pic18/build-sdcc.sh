#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds SDCC's PIC18 ("pic16") port from Debian's sdcc *source* package and caches it, keyed by version.
#
#   tools/pic18/build-sdcc.sh            build if not cached; prints the install prefix on stdout
#   DR_PIC18_CACHE=DIR tools/pic18/...   cache under DIR instead of ${XDG_CACHE_HOME:-$HOME/.cache}/mousebot-pic18
#
# Why from source: Debian's binary sdcc is built without the PIC ports ("cannot generate code for target
# 'pic16'"), but its source package keeps src/pic16 and the free runtime sources (device/lib/pic16). The
# "+dfsg" repack has no device/non-free (per-device headers and libraries): the project generates its SFR
# definitions from gputils' .inc files instead (tests/pic18_regcheck/gen_pic18_header.cpp) and never fetches
# the non-free parts from anywhere else.
#
# The source is fetched with apt-get through a private sources list (deb-src entries made from the system's
# own, in a private state folder): the system's apt configuration is never edited.
#
# Output (under the prefix): bin/sdcc, bin/sdcpp, include/pic16 (SDCC's free PIC18 headers), lib-src/pic16
# (the free runtime sources: startup, libsdcc, libm), and .complete once everything is there.
# Exit status: 0 built or cached; 3 the source package could not be fetched (no network, no deb-src); 1 a
# build step failed. Progress goes to stderr, one line per step.
set -euo pipefail

SDCC_DEB_VERSION="4.2.0+dfsg-1"   # Debian 12 (bookworm)
cache_root="${DR_PIC18_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/mousebot-pic18}"
prefix="$cache_root/sdcc-$SDCC_DEB_VERSION"
say() { echo "build-sdcc: $*" >&2; }

if [ -f "$prefix/.complete" ] && [ -f "$prefix/include/asm/pic16/features.h" ] && [ -d "$prefix/lib-src/pic16/libm" ] &&
   "$prefix/bin/sdcc" -mpic16 --version >/dev/null 2>&1; then
  echo "$prefix"
  exit 0
fi

for tool in dpkg-source gcc g++ make bison flex; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    say "missing '$tool' (tools/ensure-deps.sh installs it)"
    exit 1
  fi
done

work="$cache_root/work-$SDCC_DEB_VERSION"
rm -rf "$work"
mkdir -p "$work/apt/lists/partial" "$work/apt/parts" "$work/apt/cache/archives/partial" "$work/src"

# deb-src entries from the system's own sources (deb822 .sources files and one-line .list files).
shopt -s nullglob
for f in /etc/apt/sources.list.d/*.sources; do
  sed -e 's/^Types:.*/Types: deb-src/' "$f" > "$work/apt/parts/$(basename "$f")"
done
for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
  [ -f "$f" ] || continue
  sed -n -e 's/^[[:space:]]*deb[[:space:]]/deb-src /p' "$f" > "$work/apt/parts/$(basename "$f" .list)-src.list"
done
shopt -u nullglob
apt_opts=(-o "Dir::Etc::SourceList=/dev/null" -o "Dir::Etc::SourceParts=$work/apt/parts"
          -o "Dir::State::Lists=$work/apt/lists" -o "Dir::Cache=$work/apt/cache" -o "Debug::NoLocking=1")
if [ "$(id -u)" -eq 0 ]; then
  apt_opts+=(-o "APT::Sandbox::User=root")
fi
say "fetching Debian's sdcc $SDCC_DEB_VERSION source package (private apt lists in $work/apt)"
if ! (cd "$work/src" && apt-get "${apt_opts[@]}" -qq update >/dev/null 2>"$work/apt.log" &&
      apt-get "${apt_opts[@]}" -qq source --download-only "sdcc=$SDCC_DEB_VERSION" >>"$work/apt.log" 2>&1); then
  say "cannot fetch the sdcc source package (see $work/apt.log):"
  tail -3 "$work/apt.log" >&2 || true
  exit 3
fi
say "unpacking"
# apt checked the files against the signed index; the .dsc's own signature cannot be checked (no keyring for it).
(cd "$work/src" && dpkg-source -q -x "sdcc_$SDCC_DEB_VERSION.dsc" sdcc >"$work/dpkg-source.log" 2>&1) ||
  { say "dpkg-source failed: $work/dpkg-source.log"; exit 1; }

src="$work/src/sdcc"
jobs=$(nproc 2>/dev/null || echo 2)
say "configuring the pic16 port only"
ports_off=(mcs51 z80 z180 r2k r2ka r3ka sm83 tlcs90 ez80_z80 z80n ds390 ds400 pic14 hc08 s08 stm8 pdk13 pdk14 pdk15
           mos6502)
conf=(--enable-pic16-port --disable-ucsim --disable-sdcdb --disable-non-free --disable-device-lib
      --disable-packihx --disable-sdbinutils)
for p in "${ports_off[@]}"; do conf+=("--disable-$p-port"); done
(cd "$src" && ./configure "${conf[@]}" >"$work/configure.log" 2>&1) || { say "configure failed: $work/configure.log"; exit 1; }
# The compiler and its preprocessor only: the device library step needs device/non-free, which +dfsg drops.
say "building sdcc and sdcpp (make -j$jobs, about 2 minutes on 2 cores)"
(cd "$src" && make -j"$jobs" -C support/cpp >"$work/make.log" 2>&1 && make -j"$jobs" -C src >>"$work/make.log" 2>&1) ||
  { say "build failed: $work/make.log"; tail -5 "$work/make.log" >&2; exit 1; }

rm -rf "$prefix"
mkdir -p "$prefix/bin" "$prefix/include" "$prefix/lib-src"
cp "$src/bin/sdcc" "$src/bin/sdcpp" "$prefix/bin/"
cp -r "$src/device/include/pic16" "$prefix/include/pic16"
mkdir -p "$prefix/include/asm"
cp -r "$src/device/include/asm/pic16" "$prefix/include/asm/pic16"  # sdcc-lib.h includes ../asm/pic16/features.h
mkdir -p "$prefix/lib-src/pic16"
cp -r "$src/device/lib/pic16/startup" "$src/device/lib/pic16/libsdcc" "$src/device/lib/pic16/libm" "$prefix/lib-src/pic16/"
cp "$src/device/lib/pic16/COPYING" "$prefix/lib-src/pic16/" 2>/dev/null || true
"$prefix/bin/sdcc" -mpic16 --version >/dev/null
echo "$SDCC_DEB_VERSION" > "$prefix/.complete"
rm -rf "$work"
say "installed in $prefix"
echo "$prefix"
