# Sourced by the command-line tests: `fail MESSAGE` and a scratch folder $dir, removed
# on exit. Usage: source "$(dirname "$0")/shell_test_lib.sh" PREFIX
dir=$(mktemp -d "/tmp/tidalfrag_$1.XXXX")
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# tiny_pile_scene FILE NAME OUTPUT_DIR [THREADS]: writes a scene that only builds a
# 60-sphere aggregate (a second or so), named NAME, writing into OUTPUT_DIR, on THREADS
# threads (default 1).
tiny_pile_scene() {
  cat > "$1" <<YAML
name: $2
stages: [aggregate]
output_dir: $3
seed: 5
threads: ${4:-1}
star: {mass: 0.5 M_sun, radius: 0.5 R_sun}
orbit: {periastron_distance: 3.5e8 m, eccentricity: 0.999999}
aggregate: {count: 60, time_limit: 10}
YAML
}
