#!/usr/bin/env bash
# `tidalfrag validate` on hostile input (issue 8 part 1): exit code 2, a message naming
# the file (and the line where there is one), no crash. The ctest TIMEOUT catches hangs.
#   cli_bad_scene.sh TIDALFRAG CASE
set -u
tidalfrag=$1
case_name=$2
dir=$(mktemp -d "${TMPDIR:-/tmp}/tidalfrag_bad_scene.XXXXXX")
trap 'rm -rf "$dir"' EXIT
scene=$dir/$case_name.yaml
header='stages: [drift]
star: {mass: 1 M_sun}
orbit: {periastron_distance: 1 AU}'
line=""  # expected "file:line" when the fault has a position
case $case_name in
  malformed_yaml)  printf 'stages: [drift\nstar: {mass: 1 M_sun}\n' > "$scene"; line=2 ;;
  unclosed_quote)  printf 'name: "quickstart\nstages: [drift]\n' > "$scene"; line="" ;;
  tab_indent)      printf 'star:\n\tmass: 1 M_sun\n' > "$scene"; line="" ;;
  wrong_type_map)  printf '%s\nseed: {a: 1}\n' "$header" > "$scene"; line=4 ;;
  wrong_type_list) printf 'stages: [drift]\nstar: [1, 2]\norbit: {periastron_distance: 1 AU}\n' > "$scene"; line=2 ;;
  wrong_type_bool) printf '%s\ndrift: {age: true}\n' "$header" > "$scene"; line=4 ;;
  huge_number)     printf 'stages: [drift]\nstar: {mass: 1e400 kg}\norbit: {periastron_distance: 1 AU}\n' > "$scene"; line=2 ;;
  huge_integer)    printf '%s\nseed: 1e400\n' "$header" > "$scene"; line=4 ;;
  huge_in_unit)    printf 'stages: [drift]\nstar: {mass: 1e300 M_sun}\norbit: {periastron_distance: 1 AU}\n' > "$scene"; line=2 ;;
  huge_power)      printf 'stages: [drift]\nstar: {mass: 1 kg^99999999999}\norbit: {periastron_distance: 1 AU}\n' > "$scene"; line=2 ;;
  nan_string)      printf 'stages: [drift]\nstar: {mass: nan}\norbit: {periastron_distance: 1 AU}\n' > "$scene"; line=2 ;;
  yaml_nan)        printf 'stages: [drift]\nstar: {mass: .nan}\norbit: {periastron_distance: 1 AU}\n' > "$scene"; line=2 ;;
  inf_string)      printf 'stages: [drift]\nstar: {mass: 1 M_sun}\norbit: {periastron_distance: inf m}\n' > "$scene"; line=3 ;;
  nan_integer)     printf '%s\nthreads: nan\n' "$header" > "$scene"; line=4 ;;
  deep_nesting)    /usr/bin/python3 -c "n=10000; print('stages: [drift]\nstar: ' + '['*n + ']'*n)" > "$scene"; line="" ;;
  deep_maps)       /usr/bin/python3 -c "n=10000; print('stages: [drift]\nstar: ' + '{a: '*n + '1' + '}'*n)" > "$scene"; line="" ;;
  empty_file)      : > "$scene"; line="" ;;
  only_comments)   printf '# nothing here\n' > "$scene"; line="" ;;
  binary_junk)     /usr/bin/python3 -c "import random,sys; random.seed(8); sys.stdout.buffer.write(bytes(random.randrange(256) for _ in range(4096)))" > "$scene"; line="" ;;
  nul_bytes)       printf 'stages: [drift]\n\0\0\0star: {mass: 1 M_sun}\n' > "$scene"; line="" ;;
  scalar_document) printf '42\n' > "$scene"; line=1 ;;
  alias_bomb)      /usr/bin/python3 -c "
print('a0: &a0 [x, x, x, x, x, x, x, x, x, x]')
for i in range(1, 12): print('a%d: &a%d [' % (i, i) + ', '.join(['*a%d' % (i - 1)] * 10) + ']')
print('stages: [drift]')" > "$scene"; line="" ;;
  directory)       scene=$dir/scene_dir.yaml; mkdir "$scene"; line="" ;;
  *) echo "unknown case $case_name"; exit 1 ;;
esac
out=$("$tidalfrag" validate "$scene" 2>&1)
rc=$?
echo "$out"
fail() { echo "FAIL ($case_name): $*"; exit 1; }
[ $rc -eq 2 ] || fail "exit code $rc, expected 2"
echo "$out" | grep -qiE "segmentation|terminate called|abort|core dumped|std::" && fail "crash or internal error text"
echo "$out" | grep -qF "$scene" || fail "message does not name the file $scene"
if [ -n "$line" ]; then echo "$out" | grep -qF "$scene:$line" || fail "message does not name line $line"; fi
echo "ok ($case_name)"
