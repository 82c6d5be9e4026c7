#!/usr/bin/env bash
# Start-up and scale timings of marionette-cli with hyperfine (Debian package `hyperfine`):
# --version and `info` on the 6-DoF arm, then `info` on generated chains and binary trees of
# 1,000 / 10,000 / 100,000 links, then the peak memory of `ik --threads 2` on 100,000 queries.
# usage: scripts/bench-cli.sh [BUILD_DIR]     (default build/)
set -euo pipefail
source_dir=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath "${1:-$source_dir/build}")
cli="$build/app/marionette-cli"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

hyperfine -N --warmup 5 --runs 50 "$cli --version" "$cli info $source_dir/robots/arm6/arm6.urdf"

# a chain (each link the child of the one before) or a binary tree (link i the child of (i-1)/2)
generate() {
  python3 - "$1" "$2" >"$3" <<'PY'
import sys
links, shape = int(sys.argv[1]), sys.argv[2]
out = ['<?xml version="1.0"?>', '<robot name="generated">']
for i in range(links):
    out.append(f'<link name="l{i}"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>')
    if i:
        parent = (i - 1) // 2 if shape == "tree" else i - 1
        out.append(f'<joint name="j{i}" type="revolute"><parent link="l{parent}"/><child link="l{i}"/><origin xyz="0 0 0.01"/>'
                   '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
out.append('</robot>')
print("\n".join(out))
PY
}
commands=()
for links in 1000 10000 100000; do
  for shape in chain tree; do
    generate "$links" "$shape" "$scratch/${shape}_$links.urdf"
    commands+=("$cli info $scratch/${shape}_$links.urdf")
  done
done
hyperfine -N --warmup 1 --runs 5 --output=null "${commands[@]}"

# 100,000 ik queries on the arm, two threads: the peak resident memory
python3 - >"$scratch/queries.jsonl" <<'PY'
import math, random
random.seed(1)
for i in range(100000):
    x, y, z = 0.2 + 0.2 * random.random(), -0.2 + 0.4 * random.random(), 0.2 + 0.3 * random.random()
    print(f'{{"id": {i}, "target": {{"position": [{x:.4f}, {y:.4f}, {z:.4f}], "orientation": {{"x": 0, "y": 1, "z": 0, "w": 0}}}}}}')
PY
/usr/bin/time -v "$cli" ik "$source_dir/robots/arm6/arm6.urdf" --base base_link --tip tool0 --threads 2 \
  <"$scratch/queries.jsonl" >"$scratch/answers.jsonl" 2>"$scratch/time.txt" || true
grep -E "Maximum resident|Elapsed" "$scratch/time.txt"
echo "answers: $(wc -l <"$scratch/answers.jsonl"), solved: $(grep -c '"success":true' "$scratch/answers.jsonl" || true)"
