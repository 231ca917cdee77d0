#!/usr/bin/env bash
# Regenerates docs/img/label-window.png: a screenshot of the real soty-label window (OpenCV
# highgui, Qt backend) under Xvfb, driven by real X key presses from xdotool.
#   bash scripts/screenshot-label.sh            # uses build/bin (SOTY_BUILD_DIR to change)
# Needs xvfb-run, xdotool and imagemagick's `import` (Debian: xvfb xdotool imagemagick).
# Records one seeded one-minute game, pre-labels it with the teacher, opens it, presses
#   n (first label)  t (trails)  v (velocity arrows)  f (next unlabelled stretch)
#   2 (open a block interval)  . . (ten frames on, twice)
# and grabs the window while the block interval is being drawn; then esc and q.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${SOTY_BUILD_DIR:-$root/build}/bin"
out="${1:-$root/docs/img/label-window.png}"
for tool in xvfb-run xdotool import; do
  command -v "$tool" >/dev/null || { echo "screenshot-label: needs $tool" >&2; exit 2; }
done
for app in soty-record soty-label; do
  [[ -x "$bin/$app" ]] || { echo "screenshot-label: build $bin/$app first" >&2; exit 2; }
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$bin/soty-record" -q sim --games 1 --minutes 1 --seed 7 --out "$work"
log="$work/game-000.h5"
"$bin/soty-label" -q auto "$log" >/dev/null
mkdir -p "$(dirname "$out")"

cat >"$work/drive.sh" <<EOF
set -euo pipefail
"$bin/soty-label" "$log" --annotator demo -q &
pid=\$!
wid="\$(xdotool search --sync --name 'soty-label' | head -n 1)"
xdotool windowfocus --sync "\$wid" 2>/dev/null || xdotool windowfocus "\$wid"
sleep 1
for k in n t v f 2 period period; do xdotool key --delay 150 "\$k"; done
sleep 1
import -window "\$wid" "$out"
# Then a check of the special keys through the real window: cancel the block, label the last
# five seconds and a frame as none, delete it, undo the delete, quit.
for k in Escape End 0 Prior Left 0 Delete u q; do xdotool key --delay 150 "\$k"; done
wait "\$pid"
EOF
xvfb-run -a -s "-screen 0 1400x1000x24" bash "$work/drive.sh"
"$bin/soty-label" -q export "$log" --csv "$work/frames.csv" --per-frame
last=$(( $(wc -l <"$work/frames.csv") - 2 ))  # header, frames 0..last
want="none,$((last - 301)),$last,"
"$bin/soty-label" -q export "$log" --csv "$work/labels.csv"
if ! grep -q "^$want.*,demo," "$work/labels.csv"; then
  echo "screenshot-label: the window's keys did not give the label $want:" >&2
  cat "$work/labels.csv" >&2
  exit 1
fi
echo "wrote $out; keys esc end 0 pageup left 0 delete u q in the window gave $want" >&2
