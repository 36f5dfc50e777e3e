#!/bin/bash
# Lead-only helper: commit the listed paths plus placeholder CMakeLists for modules
# that are not ready yet, without touching the working tree of parallel work.
#   scripts/commit_snapshot.sh "message" "ready modules" path...
set -euo pipefail
msg=$1; shift
ready=$1; shift
export GIT_INDEX_FILE=$(mktemp -u /tmp/tf_index.XXXX)
git read-tree HEAD 2>/dev/null || git read-tree --empty
git add -- "$@"
for m in dem thermal dynamics; do
  case " $ready " in *" $m "*) continue;; esac
  git rm -r -q --cached --ignore-unmatch "$m" "tests/$m" "bench/$m" >/dev/null
  blob=$(printf 'add_library(tidalfrag_%s INTERFACE)\ntarget_link_libraries(tidalfrag_%s INTERFACE tidalfrag_core)\n' $m $m | git hash-object -w --stdin)
  git update-index --add --cacheinfo 100644,$blob,$m/CMakeLists.txt
done
tree=$(git write-tree)
parent=$(git rev-parse -q --verify HEAD || true)
commit=$(git commit-tree $tree ${parent:+-p $parent} -m "$msg")
git update-ref refs/heads/main $commit
rm -f $GIT_INDEX_FILE
echo "committed $commit"
