#!/bin/bash
# Renders every room set behind the shipped RN-Net (docs/rnnet-training.md, steps 1-3g) and the
# held-out sets its candidates were scored on, into ROOT, with render_dataset.sh (which skips
# finished rooms, so an interrupted run resumes). Why one script: the rooms are not kept in the
# repository and a new machine starts without them (session 9), so fine-tuning from the shipped
# model (tools/rnnet/import_model.py) first needs them all again, with the same seeds.
# usage: render_training_sets.sh RIG ROOT [--list] [SET...]   (default: every set, in this order)
#   --list   print the sets and their render_dataset.sh arguments, render nothing
# Render times per room at 512x1024 measured here in session 9 (2 cores, while other work ran):
# classic specular 11 s, noir 17 s, classroom 33 s, plus about 1 s of stereo depth; 256x512 takes
# about a quarter. All of it (2156 rooms at 256x512, 261 held-out and fit rooms at 512x1024, as of
# session 27): 3-4 hours.
set -euo pipefail
rig=${1:?rig binary}; root=${2:?output root}; shift 2
here=$(cd "$(dirname "$0")" && pwd)
list=0
if [[ "${1:-}" == --list ]]; then list=1; shift; fi
# name first last size stereo|mono style matte|specular|matte-sun|specular-sun|specular-sun-tall|specular-dark-floor
sets=(
  "synth-train 1000 1106 256x512 mono classic matte"
  "stereo-train 1000 1064 256x512 stereo classic matte"
  "stereo-train 1200 1499 256x512 stereo classic specular"
  "dark-train 20000 20239 256x512 stereo dark matte"
  "dark-train2 20240 20333 256x512 stereo dark matte"
  "dark-train2 20600 20899 256x512 stereo dark specular"
  "noir-train-v2 40100 40399 256x512 stereo noir specular"
  "classroom-train 50000 50149 256x512 stereo classroom specular"
  "sun-noir 40400 40499 256x512 stereo noir specular-sun"
  "sun-dark 20900 20979 256x512 stereo dark specular-sun"
  "sun-classroom 50150 50189 256x512 stereo classroom specular-sun"
  "sun-classic 1500 1539 256x512 stereo classic specular-sun"
  "darkfloor-noir 40700 40759 256x512 stereo noir specular-dark-floor"
  "darkfloor-dark 21100 21159 256x512 stereo dark specular-dark-floor"
  "sunwall-dark 21200 21299 256x512 stereo dark specular-sun-tall"
  "sunwall-classic 1600 1659 256x512 stereo classic specular-sun-tall"
  "sunwall-noir 40800 40859 256x512 stereo noir specular-sun-tall"
  "heldout-classic-512 9000 9019 512x1024 stereo classic matte"
  "heldout-dark-512 29000 29019 512x1024 stereo dark matte"
  "heldout-spec-classic-512 9100 9119 512x1024 stereo classic specular"
  "heldout-spec-dark-512 29100 29119 512x1024 stereo dark specular"
  "noir-heldout-512-v2 49000 49019 512x1024 stereo noir specular"
  "classroom-heldout-512 59000 59011 512x1024 stereo classroom specular"
  "heldout-sun-noir-512 49100 49109 512x1024 stereo noir specular-sun"
  "heldout-darkfloor-512 29200 29204 512x1024 stereo dark specular-dark-floor"
  "heldout-sunwall-512 29300 29304 512x1024 stereo dark specular-sun-tall"
  # The gloss corrector's fit (tools/shading/fit_gloss_corrector.py; session 24 rendered these
  # into one folder per held-out style name): 4 rooms of each held-out style, seeds first+10..13.
  "gloss-fit-classic 9010 9013 512x1024 stereo classic matte"
  "gloss-fit-dark 29010 29013 512x1024 stereo dark matte"
  "gloss-fit-spec-classic 9110 9113 512x1024 stereo classic specular"
  "gloss-fit-spec-dark 29110 29113 512x1024 stereo dark specular"
  "gloss-fit-noir 49010 49013 512x1024 stereo noir specular"
  "gloss-fit-classroom 59010 59013 512x1024 stereo classroom specular"
  # Session 25: two more five-room slices of every held-out style (pipeline/refine/README.md).
  # "third five" (seeds first+15..19) confirmed the shipped gloss corrector; five of its styles'
  # seeds lie inside the 20-room heldout-*-512 sets above. "fourth five" (first+20..24, never
  # rendered before) chose among refitted variants.
  "third5-classic 9015 9019 512x1024 stereo classic matte"
  "third5-dark 29015 29019 512x1024 stereo dark matte"
  "third5-spec-classic 9115 9119 512x1024 stereo classic specular"
  "third5-spec-dark 29115 29119 512x1024 stereo dark specular"
  "third5-noir 49015 49019 512x1024 stereo noir specular"
  "third5-classroom 59015 59019 512x1024 stereo classroom specular"
  "third5-sun-noir 49115 49119 512x1024 stereo noir specular-sun"
  "fourth5-classic 9020 9024 512x1024 stereo classic matte"
  "fourth5-dark 29020 29024 512x1024 stereo dark matte"
  "fourth5-spec-classic 9120 9124 512x1024 stereo classic specular"
  "fourth5-spec-dark 29120 29124 512x1024 stereo dark specular"
  "fourth5-noir 49020 49024 512x1024 stereo noir specular"
  "fourth5-classroom 59020 59024 512x1024 stereo classroom specular"
  "fourth5-sun-noir 49120 49124 512x1024 stereo noir specular-sun"
  # Session 27: "sixth five" (first+30..34, never rendered before) confirmed the plane flattening
  # chosen on fourth5-* and gloss-fit-* (pipeline/refine/README.md, "Plane flattening").
  "sixth5-classic 9030 9034 512x1024 stereo classic matte"
  "sixth5-dark 29030 29034 512x1024 stereo dark matte"
  "sixth5-spec-classic 9130 9134 512x1024 stereo classic specular"
  "sixth5-spec-dark 29130 29134 512x1024 stereo dark specular"
  "sixth5-noir 49030 49034 512x1024 stereo noir specular"
  "sixth5-classroom 59030 59034 512x1024 stereo classroom specular"
  "sixth5-sun-noir 49130 49134 512x1024 stereo noir specular-sun"
)
known=" $(for s in "${sets[@]}"; do echo -n "${s%% *} "; done)"
for want in "$@"; do
  [[ "$known" == *" $want "* ]] || { echo "render_training_sets: no set '$want' (sets:$known)" >&2; exit 2; }
done
for s in "${sets[@]}"; do
  read -r name first last size stereo style finish <<<"$s"
  if [[ $# -gt 0 && " $* " != *" $name "* ]]; then continue; fi
  if [[ $list == 1 ]]; then
    echo "$name: render_dataset.sh RIG $root/$name $first $last $size 2 $stereo $style $finish"
    continue
  fi
  echo "render_training_sets: $name seeds $first-$last ($size, $stereo, $style, $finish)" >&2
  "$here/render_dataset.sh" "$rig" "$root/$name" "$first" "$last" "$size" 2 "$stereo" "$style" "$finish"
done
[[ $list == 1 ]] && exit 0
# The int8 calibration folder of step 5: links to 8 classic and 8 dark training rooms.
if [[ -d "$root/synth-train" && -d "$root/dark-train" ]]; then
  mkdir -p "$root/calib-mixed"
  for seed in $(seq 1000 1007); do ln -sfn "../synth-train/seed0$seed" "$root/calib-mixed/seed0$seed"; done
  for seed in $(seq 20000 20007); do ln -sfn "../dark-train/seed$seed" "$root/calib-mixed/seed$seed"; done
fi
# The shipped model's calibration (docs/rnnet-training.md step 3t): 16 stereo training rooms of
# every style, for `rig rnnet-quantize --depth-file depth_stereo.exr`.
calib_stereo="stereo-train/seed01204 stereo-train/seed01205 stereo-train/seed01206
  stereo-train/seed01207 stereo-train/seed01208 dark-train/seed20000 dark-train/seed20001
  dark-train/seed20002 dark-train2/seed20604 dark-train2/seed20605 noir-train-v2/seed40100
  noir-train-v2/seed40101 noir-train-v2/seed40102 noir-train-v2/seed40103
  classroom-train/seed50004 classroom-train/seed50005"
if [[ -d "$root/stereo-train" && -d "$root/dark-train" && -d "$root/dark-train2" &&
      -d "$root/noir-train-v2" && -d "$root/classroom-train" ]]; then
  mkdir -p "$root/calib-stereo"
  for room in $calib_stereo; do ln -sfn "../$room" "$root/calib-stereo/$(basename "$room")"; done
fi
