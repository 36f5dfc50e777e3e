#!/usr/bin/env bash
# `tidalfrag validate` on hostile input: exit code 2, a message naming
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
expect=""  # text the message must hold
extra=()
where=""  # what the message must name; the scene file unless a case says otherwise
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
  # No silent values: each of these used to be accepted with a value the user did not mean.
  duplicate_key)     printf '%s\nseed: 5\nseed: 99\n' "$header" > "$scene"; line=5; expect="duplicate key" ;;
  duplicate_section) printf '%s\norbit: {periastron_distance: 2 AU}\n' "$header" > "$scene"; line=4; expect="duplicate key" ;;
  empty_value)       printf '%s\nseed:\n' "$header" > "$scene"; line=4; expect="has no value" ;;
  null_value)        printf '%s\nthreads: null\n' "$header" > "$scene"; line=4; expect="has no value" ;;
  # A --set value is reported as that --set (its YAML marks point into the override text).
  empty_override)    printf '%s\n' "$header" > "$scene"; extra=(--set seed=); line=""; where="--set seed="; expect="has no value" ;;
  underflow)         printf 'stages: [drift]\nstar: {mass: 1 M_sun}\norbit: {periastron_distance: 1 AU, eccentricity: 1e-400}\n' > "$scene"; line=3; expect="underflows" ;;
  underflow_in_unit) printf 'stages: [drift]\nstar: {mass: 1e-307 g}\norbit: {periastron_distance: 1 AU}\n' > "$scene"; line=2; expect="underflows" ;;
  second_document)   printf '%s\n---\nseed: 99\n' "$header" > "$scene"; line=5; expect="second YAML document" ;;
  snapshot_after_end) printf 'stages: [aggregate, flyby]\nstar: {mass: 0.5 M_sun}\norbit: {periastron_distance: 3.5e8 m}\nflyby:\n  end_time: 2 h\n  snapshots: {times: [1 h, 3 h]}\n' > "$scene"; line=6; expect="after end_time" ;;
  snapshot_before_start) printf 'stages: [aggregate, flyby]\nstar: {mass: 0.5 M_sun}\norbit: {periastron_distance: 3.5e8 m}\nflyby:\n  start_time: -1 h\n  snapshots: {times: [-2 h]}\n' > "$scene"; line=6; expect="before start_time" ;;
  unused_input)      printf '%s\ndrift: {age: 1 Myr}\ninputs: {aggregate: elsewhere/aggregate.h5}\n' "$header" > "$scene"; line=5; expect="no stage of this scene reads" ;;
  fifo)              scene=$dir/fifo.yaml; mkfifo "$scene"; line=""; expect="not a regular file" ;;
  dev_zero)          scene=/dev/zero; line=""; expect="not a regular file" ;;
  oversized)         /usr/bin/python3 -c "print('stages: [drift]\n' + '#' * (5 << 20))" > "$scene"; line=""; expect="at most" ;;
  # Alias cycles (issue 32 item 6): refused at once, in bounded memory (ulimit below).
  map_alias_cycle)   printf 'stages: [drift]\nstar: &s {mass: 0.5 M_sun, self: *s}\norbit: {periastron_distance: 1 AU}\n' > "$scene"; line=2; expect="cycle" ;;
  list_alias_cycle)  printf '%s\ndrift: &d {age: 1 Myr, x: [*d]}\n' "$header" > "$scene"; line=4; expect="cycle" ;;
  # --set values held to the file's rules (issue 32 item 10).
  override_duplicate_key) printf '%s\n' "$header" > "$scene"; extra=(--set 'star={mass: 1 M_sun, mass: 2 M_sun}'); where="--set star="; expect="duplicate key" ;;
  override_second_document) printf '%s\n' "$header" > "$scene"; extra=(--set $'seed=5\n---\n6'); where="--set seed="; expect="second YAML document" ;;
  override_cycle)    printf '%s\n' "$header" > "$scene"; extra=(--set 'star=&s {mass: 1 M_sun, self: *s}'); where="--set star="; expect="cycle" ;;
  absurd_star_mass)  printf 'stages: [drift]\nstar: {mass: 1e300 kg}\norbit: {periastron_distance: 1 AU}\n' > "$scene"; line=2; expect="key 'star.mass'" ;;
  nul_in_value)      printf 'stages: [drift]\nstar: {mass: "0.5 M_sun\\0junk"}\norbit: {periastron_distance: 1 AU}\n' > "$scene"; line=2; expect="NUL" ;;
  *) echo "unknown case $case_name"; exit 1 ;;
esac
# Bounded memory too: a walk that grows without end fails here rather than swapping. An
# AddressSanitizer build reserves terabytes of shadow address space and cannot start under
# ulimit -v; there the sanitizer's own allocator limits stand in for it.
vlimit=4194304
grep -qa "__asan_init" "$tidalfrag" && vlimit=unlimited
out=$(ulimit -v $vlimit; timeout 10 "$tidalfrag" validate "$scene" "${extra[@]}" 2>&1)
rc=$?
echo "$out"
fail() { echo "FAIL ($case_name): $*"; exit 1; }
[ $rc -eq 2 ] || fail "exit code $rc, expected 2"
echo "$out" | grep -qiE "segmentation|terminate called|abort|core dumped|std::" && fail "crash or internal error text"
where=${where:-$scene}
echo "$out" | grep -qF -- "$where" || fail "message does not name $where"
if [ -n "$expect" ]; then echo "$out" | grep -qF "$expect" || fail "message does not say '$expect'"; fi
if [ -n "$line" ]; then echo "$out" | grep -qF "$scene:$line" || fail "message does not name line $line"; fi
echo "ok ($case_name)"
