#!/bin/sh
# Makes the arm64 .deb in a cross-build folder and exercises it: architecture, the written
# Depends, aarch64 programs; then, unpacked into a scratch root layered on the sysroot, the
# packaged programs start under qemu and the packaged `rig` processes a small `rig synth` room
# with the packaged model (every output file checked against the manifest's SHA-256).
#
# Usage: scripts/arm64-package.sh BUILD_DIR SYSROOT
# Environment: RIG_NATIVE_RIG, a host `rig` to process the same room for comparison (default
# build/tools/rig/rig in the repository, skipped when missing); RIG_QEMU_CPU (default max).
set -eu

build=$1
sysroot=$2
repo=$(cd "$(dirname "$0")/.." && pwd)
out=$build/package
native_rig=${RIG_NATIVE_RIG:-$repo/build/tools/rig/rig}
cpu=${RIG_QEMU_CPU:-max}

fail() {
  echo "arm64-package: $*" >&2
  exit 1
}

rm -rf "$out"
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$out" >"$build/cpack.log" 2>&1 ||
  { cat "$build/cpack.log" >&2; fail "cpack failed"; }
deb=$(ls "$out"/rig_*_arm64.deb) || fail "no rig_*_arm64.deb in $out"
[ "$(dpkg-deb -f "$deb" Architecture)" = arm64 ] || fail "$deb is not Architecture: arm64"
written=$(grep -v '^#' "$repo/packaging/arm64-depends.txt" | paste -sd, | sed 's/,/, /g')
[ "$(dpkg-deb -f "$deb" Depends)" = "adduser, $written" ] ||
  fail "Depends is '$(dpkg-deb -f "$deb" Depends)', not adduser + packaging/arm64-depends.txt"

# The scratch root: the sysroot's files as hard links (same file system; cheap, and nothing
# here writes to them: the package only adds paths the sysroot does not have), the package
# unpacked over it. qemu -L makes it the root the programs' loader and libraries come from.
root=$out/root
if ! cp -al "$sysroot" "$root" 2>/dev/null; then
  rm -rf "$root"
  cp -as "$(realpath "$sysroot")" "$root"  # another file system: symbolic links instead
fi
dpkg-deb --contents "$deb" | awk '$1 !~ /^d/ { print $6 }' | sed 's|^\./||' >"$out/files.txt"
while read -r path; do
  [ ! -e "$root/$path" ] || fail "the sysroot already has /$path, which the package installs"
done <"$out/files.txt"
dpkg-deb -x "$deb" "$root"
run() { qemu-aarch64-static -cpu "$cpu" -L "$root" "$@"; }

programs=$(grep '^usr/bin/' "$out/files.txt" | sed "s|^|$root/|")
[ -n "$programs" ] || fail "the package installs no program in /usr/bin"
for exe in $programs; do
  file -b "$exe" | grep -q "ARM aarch64" || fail "$exe is not an aarch64 program: $(file -b "$exe")"
  run "$exe" --help >/dev/null || fail "$(basename "$exe") --help fails under qemu"
done
run "$root/usr/bin/rig" --help | grep -q "process" || fail "packaged rig --help lists no process"

# A small room, processed by the packaged rig with the model it finds beside itself.
work=$out/smoke
mkdir -p "$work"
start=$(date +%s)
run "$root/usr/bin/rig" synth --seed 1 --size 128x256 --out "$work/room" >"$work/synth.log" 2>&1 ||
  { cat "$work/synth.log" >&2; fail "packaged rig synth failed"; }
run "$root/usr/bin/rig" process --top "$work/room/top.png" --bottom "$work/room/bottom.png" --baseline 0.2 \
  --threads 2 --out "$work/result" >"$work/process.log" 2>&1 ||
  { cat "$work/process.log" >&2; fail "packaged rig process failed"; }
seconds=$(($(date +%s) - start))
manifest=$work/result/manifest.json
[ -f "$manifest" ] || fail "no $manifest"
[ ! -e "$work/result.partial" ] || fail "$work/result.partial left behind"
# The one int8 model the package ships (named in cmake/ShippedModels.cmake).
packaged_model=$(ls "$root"/usr/share/rig/models/*-int8.rnm 2>/dev/null) || fail "no int8 model under /usr/share/rig/models in the package"
python3 - "$manifest" "$work/result" "$packaged_model" <<'PY' || fail "the output folder does not match its manifest"
import hashlib, json, os, sys
manifest, result, model = sys.argv[1:]
with open(manifest) as f:
    m = json.load(f)
def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()
problems = []
files = m.get("files", {})
for name in ["depth.exr", "normal.exr", "reflectance.png", "reflectance_refined.png",
             "shading.exr", "light_0.exr", "insert_0.png", "preview.png", "points.ply"]:
    if name not in files:
        problems.append(f"{name} is not in the manifest")
for name, digest in files.items():
    path = os.path.join(result, name)
    if not os.path.isfile(path):
        problems.append(f"{name} is listed but missing")
    elif sha(path) != digest:
        problems.append(f"{name}: SHA-256 differs from the manifest")
unlisted = set(os.listdir(result)) - set(files) - {"manifest.json"}
if unlisted:
    problems.append(f"files not in the manifest: {sorted(unlisted)}")
used = m.get("inputs", {}).get("model") or m["parameters"].get("model") or {"path": "?"}
if m.get("quality", {}).get("normal_source") != "rnnet int8":
    problems.append(f"normals from {m.get('quality', {}).get('normal_source')}, not rnnet int8")
if os.path.realpath(used["path"]) != os.path.realpath(model):
    problems.append(f"model {used['path']} is not the packaged {model}")
elif used["sha256"] != sha(model):
    problems.append("the manifest's model SHA-256 is not the packaged model's")
for p in problems:
    print("  " + p, file=sys.stderr)
print(f"  {len(files)} files, each matching its SHA-256; model {used['path']}; "
      f"{m['seconds']['total']:.1f} s in rig process under qemu")
sys.exit(1 if problems else 0)
PY

# Scores against the room's ground truth, and the same room through the host's rig beside them
# (x86-64 and aarch64 round floating point differently, so they are close, not equal).
run "$root/usr/bin/rig" eval --gt "$work/room" --pred "$work/result" --json "$work/eval.json" \
  >/dev/null || fail "packaged rig eval failed"
if [ -x "$native_rig" ]; then
  "$native_rig" process --top "$work/room/top.png" --bottom "$work/room/bottom.png" \
    --baseline 0.2 --threads 2 --model "$packaged_model" --quiet --out "$work/native" \
    >/dev/null 2>&1 ||
    fail "$native_rig process failed on the same room"
  "$native_rig" eval --gt "$work/room" --pred "$work/native" --json "$work/native-eval.json" \
    >/dev/null || fail "$native_rig eval failed"
fi
python3 - "$work/eval.json" "$work/native-eval.json" <<'PY'
import json, os, sys
def flat(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from flat(v, prefix + k + ".")
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            yield prefix + k, v
arm = dict(flat(json.load(open(sys.argv[1]))))
native = dict(flat(json.load(open(sys.argv[2])))) if os.path.exists(sys.argv[2]) else {}
print(f"  {'score':40s} {'arm64 (qemu)':>14s} {'x86-64' if native else '':>14s}")
for k, v in arm.items():
    other = f"{native[k]:14.4f}" if k in native else ""
    print(f"  {k:40s} {v:14.4f} {other}")
PY
if [ -x "$native_rig" ]; then
  "$native_rig" synth --seed 1 --size 128x256 --out "$work/native-room" >/dev/null 2>&1 ||
    fail "$native_rig synth failed"
  for image in top.png bottom.png depth.exr; do
    if cmp -s "$work/room/$image" "$work/native-room/$image"; then same=identical; else same=different; fi
    echo "  rig synth seed 1 $image: arm64 and x86-64 $same"
  done
  # How far apart: the arm64 render's maps scored against the x86-64 render's.
  "$native_rig" eval --gt "$work/native-room" --pred "$work/room" --normal "$work/room/normal.exr" \
    --reflectance "$work/room/reflectance.exr" --reflectance-gt "$work/native-room/reflectance.exr" |
    grep -iE "absrel|mae|smse" | head -n 6 | sed 's/^/  arm64 render vs x86-64 render: /'
fi
echo "arm64 package: $deb ($(du -k "$deb" | cut -f1) KiB; $(for exe in $programs; do basename "$exe"; done | paste -sd' ') run under qemu;" \
  "packaged rig synth + process of a 128x256 room in ${seconds} s)"
