#!/bin/sh
# Every number of an old README is still in the new README or docs/*.md (issue 14: the README
# shrank to a guide; its notebook moved to docs/). Numbers are standalone tokens (not parts of
# names such as naca0012), compared as written; numbers changed on purpose are listed with their
# reason in numbers_moved.txt.
# Usage: tests/docs/check_numbers.sh OLD_README    e.g. git show 3efb599:README.md > /tmp/old.md
set -u
old=$1
nums() { # file... -> one number per line, sorted, unique
  cat "$@" | sed 's/[A-Za-z_][A-Za-z_0-9]*[0-9][A-Za-z_0-9]*/ /g' |
    grep -o '[0-9][0-9.,]*' | sed 's/[.,]*$//' | sort -u
}
nums "$old" > "${TMPDIR:-/tmp}/qp_nums_old.$$"
nums README.md docs/*.md > "${TMPDIR:-/tmp}/qp_nums_new.$$"
# numbers changed on purpose, each with its reason (tests/docs/numbers_moved.txt)
moved="$(dirname "$0")/numbers_moved.txt"
[ -f "$moved" ] && grep -v '^#' "$moved" | sed 's/ *|.*//' >> "${TMPDIR:-/tmp}/qp_nums_new.$$"
sort -u -o "${TMPDIR:-/tmp}/qp_nums_new.$$" "${TMPDIR:-/tmp}/qp_nums_new.$$"
missing=$(comm -23 "${TMPDIR:-/tmp}/qp_nums_old.$$" "${TMPDIR:-/tmp}/qp_nums_new.$$")
n_old=$(wc -l < "${TMPDIR:-/tmp}/qp_nums_old.$$")
rm -f "${TMPDIR:-/tmp}/qp_nums_old.$$" "${TMPDIR:-/tmp}/qp_nums_new.$$"
if [ -n "$missing" ]; then
  echo "numbers of $old missing from README.md and docs/*.md:"; echo "$missing" | sed 's/^/  /'
  exit 1
fi
echo "all $n_old distinct numbers of $old are in README.md or docs/*.md"
