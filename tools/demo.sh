#!/usr/bin/env bash
# The demo: builds lumis and detects the lights in the bundled path-traced panoramas,
# printing what it found next to the ground truth (data/panoramas/*.json).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh

lumis=build/cli/lumis
for scene in two_lamps_warm_cool sun_high seam_lamp zenith_lamp; do
  echo
  "$lumis" lights "data/panoramas/$scene.exr"
  python3 - "data/panoramas/$scene.json" <<'PY' 2>/dev/null || true
import json, sys
d = json.load(open(sys.argv[1]))
for e in d["emitters"]:
    x, y, z = e["direction_lumis"]
    import math
    print("  truth: azimuth %8.2f°  elevation %8.2f°  radius %5.2f°" %
          (math.degrees(math.atan2(x, y)), math.degrees(math.asin(max(-1, min(1, z)))), e["angular_radius_deg"]))
PY
done
echo
echo "JSON for one panorama (lumis lights PANO --json):"
"$lumis" lights data/panoramas/seam_lamp.exr --json
echo
echo "The thesis pipeline on the seam lamp (it splits the lamp at the panorama's edge):"
"$lumis" lights data/panoramas/seam_lamp.exr --mode thesis

echo
echo "An AR frame: the sample room's panorama lights a virtual sphere composited into its camera frame"
mkdir -p build/demo
"$lumis" render samples/ar_room/scene.json --out build/demo/ar_room.png
echo "The AR frame is build/demo/ar_room.png (path-traced reference: data/ar/ar_room_warm_lamp_ar_obj.png)."

echo
echo "The live pipeline on a still 360° image as a 30-frame stream: the lights are detected once,"
echo "confirmed by the filter on the 3rd frame, and kept while the frame does not change (docs/live.md)"
"$lumis" live --pano-video data/panoramas/two_lamps_warm_cool.exr --frames 30 --stats --quiet
