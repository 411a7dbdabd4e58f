#!/usr/bin/env bash
# Plugins in the build tree: the pd_damping example as a plugin of the fitbench
# executable (listed, run, wrapped by tdpc, found through FITBENCH_PLUGIN_PATH),
# and every refusal with exit 2 and the file named: a missing file, a library
# that is not a plugin, another ABI, a name already taken.
#   tests/plugin/plugin_test.sh FITBENCH PD_DAMPING.so SKEWED.so
set -euo pipefail
fitbench=$1 plugin=$2 skewed=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "plugin_test: $*" >&2; exit 1; }
# expect_refusal MESSAGE ARGS...: exit 2, MESSAGE on stderr, nothing on stdout.
expect_refusal() {
  local msg=$1 rc=0
  shift
  "$fitbench" "$@" >"$work/out" 2>"$work/err" || rc=$?
  [[ $rc == 2 ]] || fail "$* exited $rc (expected 2): $(cat "$work/err")"
  grep -qF -- "$msg" "$work/err" || fail "$*: expected '$msg' in: $(cat "$work/err")"
  [[ ! -s $work/out ]] || fail "$*: printed output although refused: $(cat "$work/out")"
}

out=$("$fitbench" --plugin "$plugin" controllers)
grep -qx "pd_damping" <<<"$out" || fail "pd_damping not listed"
grep -q -- "- damping (default 50,50,0,2,2,0)" <<<"$out" || fail "pd_damping's own row not listed"
grep -q -- "- fdot_cutoff_hz (default 15)" <<<"$out" || fail "pd_damping lacks the zoo law's rows"
# The option after the subcommand, and from the environment.
out=$("$fitbench" controllers --plugin "$plugin")
grep -qx "pd_damping" <<<"$out" || fail "--plugin after the subcommand not taken"
mkdir "$work/dir" && cp "$plugin" "$work/dir/"
out=$(FITBENCH_PLUGIN_PATH="$work/dir" "$fitbench" controllers)
grep -qx "pd_damping" <<<"$out" || fail "FITBENCH_PLUGIN_PATH (a directory) not taken"
out=$(FITBENCH_PLUGIN_PATH="$plugin" "$fitbench" --plugin "$plugin" controllers)  # the same file twice: once
[[ $(grep -cx "pd_damping" <<<"$out") == 1 ]] || fail "a plugin named twice registered twice"

# It runs, alone and inside tdpc, and its parameters are checked.
"$fitbench" --plugin "$plugin" episode --controller pd_damping --time-limit 0.05 --settle-s 0.02 >/dev/null ||
  fail "episode with pd_damping failed"
"$fitbench" --plugin "$plugin" episode --controller tdpc --param inner=pd_damping --param damping=10,10,0,1,1,0 \
  --time-limit 0.05 --settle-s 0.02 >/dev/null || fail "tdpc around pd_damping failed"
expect_refusal "damping[3]" --plugin "$plugin" episode --controller pd_damping --param damping=1,1,1,-1,1,1 --time-limit 0.05

# A Slurm sweep's jobs load the plugins this command loaded.
"$fitbench" --plugin "$plugin" slurm smoke --shards 2 --out "$work/slurm" >/dev/null || fail "slurm with a plugin failed"
abs=$(realpath "$plugin")
for f in "$work"/slurm/fitbench_smoke_shards.sbatch "$work"/slurm/fitbench_smoke_merge.sbatch; do
  grep -qF -- "--plugin '$abs'" "$f" || fail "$f does not load the plugin: $(cat "$f")"
done

expect_refusal "no such file" --plugin "$work/none.so" controllers
expect_refusal "not a fitbench plugin" --plugin "$(ldd "$fitbench" | awk '/libm\.so/ {print $3}')" controllers
expect_refusal "built against another fitbench ABI (plugin: abi 0;" --plugin "$skewed" controllers
expect_refusal "rebuild it against the installed package" --plugin "$skewed" controllers
FITBENCH_PLUGIN_PATH="$work/none.so" expect_refusal "FITBENCH_PLUGIN_PATH: plugin '$work/none.so': no such file" controllers
cp "$plugin" "$work/copy.so"  # another file registering the same name
expect_refusal "controller 'pd_damping' is already registered" --plugin "$plugin" --plugin "$work/copy.so" controllers
echo "plugin_test: passed"
