#!/usr/bin/env bash
# Stage an install of kron, build the outside plugin example against it with
# find_package(kron), and load the result with --plugin and with KRON_PLUGIN_PATH; build
# and run the embedding example against it; import the installed Python module.
set -euo pipefail
build_dir=$1
example=$2
python=${3:-python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/stage" > "$work/install.log"
cmake -S "$example" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/stage" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/build" -j2 > "$work/build.log"
(cd "$work/build" && ctest --output-on-failure > "$work/ctest.log") || { cat "$work/ctest.log"; exit 1; }
plugin=$(find "$work/build" -name 'libacme_*.so' | head -n 1)
[ -n "$plugin" ] || { echo "no plugin was built"; exit 1; }
kron="$work/stage/bin/kron"
# The installed program finds its own plugins in <prefix>/lib/kron/plugins.
"$kron" plugins list | grep "kron.inverter.droop" > /dev/null
"$kron" --plugin "$plugin" plugins check acme.load.freqdep
KRON_PLUGIN_PATH=$(dirname "$plugin") "$kron" plugins list | grep "acme.load.freqdep" > /dev/null
# (grep reads all of the output: with -q it would exit early and, under pipefail, fail
# the pipeline whenever kron is still writing.)
# And it runs in a study.
sed "s|@NETWORK@|$(cd "$(dirname "$0")/.." && pwd)/networks/ieee37/ieee37.json|" "$example/scenario.toml.in" > "$work/s.toml"
KRON_PLUGIN_PATH=$(dirname "$plugin") "$kron" steady "$work/s.toml" | grep "acme.load.freqdep" > /dev/null
# An embedding program: kron::engine from the same install, its plugins found beside it.
embed="$(dirname "$example")/embed"
cmake -S "$embed" -B "$work/embed" -DCMAKE_PREFIX_PATH="$work/stage" -DCMAKE_BUILD_TYPE=Release > "$work/embed.log"
cmake --build "$work/embed" -j2 >> "$work/embed.log" || { cat "$work/embed.log"; exit 1; }
"$work/embed/droop_sweep"
# And the installed Python module, from another folder.
(cd "$work" && PYTHONPATH="$work/stage/lib/python3/dist-packages" "$python" -c \
  'import kron; assert "kron.inverter.droop" in {m["id"] for m in kron.plugins()}')
echo "install test: ok"
