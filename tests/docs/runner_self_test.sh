#!/bin/bash
# run_doc_commands.py on a tiny manual: a good block passes, a broken one fails the run
# and is named by file and line; an unmarked broken block is not run.
set -u
runner=$1
tidalfrag=$2
dir=$(mktemp -d "${TMPDIR:-/tmp}/tidalfrag_docs_self.XXXXXX")
trap 'rm -rf "$dir"' EXIT
mkdir -p "$dir/docs" "$dir/configs"
cat > "$dir/README.md" <<'MD'
# A manual

<!-- docs-test -->
```sh
build/tidalfrag version
```

    build/tidalfrag no-such-command      # not marked: never run
MD
cat > "$dir/docs/page.md" <<'MD'
Text.

<!-- docs-test: timeout=30 -->

    build/tidalfrag stages
    build/tidalfrag validate configs/missing.yaml \
        --quiet
MD
out=$(/usr/bin/python3 "$runner" "$dir" "$tidalfrag" 2>&1); rc=$?
echo "$out"
[ $rc -eq 1 ] || { echo "FAIL: the runner exited $rc, expected 1"; exit 1; }
grep -q "^ok   README.md:5 (1 commands" <<< "$out" || { echo "FAIL: the good block did not pass"; exit 1; }
grep -q "^FAIL docs/page.md:5: exit 2: build/tidalfrag validate configs/missing.yaml --quiet" <<< "$out" ||
  { echo "FAIL: the broken block is not named by file and line"; exit 1; }
grep -q "no-such-command" <<< "$out" && { echo "FAIL: an unmarked block ran"; exit 1; }
echo "ok"
