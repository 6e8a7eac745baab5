#!/usr/bin/env bash
# Fetches Debian's mbedtls source package (the version of libmbedtls-dev, which the host links) and
# unpacks it to build/third_party/mbedtls-VERSION, where the board build compiles its few modules
# from (cmake/mbedtls.cmake; docs/security.md, "Crypto from mbedTLS").
#
# It uses a private source list and private package lists in a temporary folder: the machine's apt
# configuration is not touched. The archive's URI is read from the machine's own deb source list.
# Idempotent: when the unpacked tree carries its stamp, it only checks and exits.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
version=2.28.3
debian_revision=1
# SHA-256 of mbedtls_${version}.orig.tar.gz, as the package's .dsc lists it.
sha256=3b4953aa55a681e084d31892d9904cc5328d6b4958ea57b90ae4b4f94ae69a8d
dest="$root/build/third_party/mbedtls-$version"
stamp="$dest/.ftskill-unpacked"

if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$sha256" ]; then
  echo "fetch-mbedtls-source: mbedtls $version sources present in ${dest#$root/}"
  exit 0
fi

# The URI of the first deb source (deb822 .sources first, then one-line lists).
uri=""
for f in /etc/apt/sources.list.d/*.sources; do
  [ -f "$f" ] || continue
  uri=$(awk '/^URIs:/ {print $2; exit}' "$f")
  [ -n "$uri" ] && break
done
if [ -z "$uri" ]; then
  uri=$(grep -h -E '^deb ' /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null \
        | sed -E 's/^deb (\[[^]]*\] )?//' | awk '{print $1; exit}')
fi
if [ -z "$uri" ]; then
  echo "fetch-mbedtls-source: no deb source found in /etc/apt to fetch the mbedtls source package from" >&2
  exit 1
fi
suite=$(. /etc/os-release && echo "${VERSION_CODENAME:-bookworm}")

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/lists/partial" "$work/cache/archives/partial"
echo "deb-src [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] $uri $suite main" > "$work/sources.list"
apt_opts=(-o "Dir::Etc::SourceList=$work/sources.list" -o Dir::Etc::SourceParts=/dev/null
          -o "Dir::State::Lists=$work/lists" -o "Dir::Cache=$work/cache" -o Debug::NoLocking=1
          -o APT::Sandbox::User=root)
echo "fetch-mbedtls-source: fetching mbedtls $version-$debian_revision sources"
apt-get -qq "${apt_opts[@]}" update
(cd "$work" && apt-get -qq "${apt_opts[@]}" source --download-only "mbedtls=$version-$debian_revision")
tarball="$work/mbedtls_$version.orig.tar.gz"
echo "$sha256  $tarball" | sha256sum --check --quiet

rm -rf "$dest"
mkdir -p "$dest"
# The release tarball has one top folder; keep the library and its headers and licence.
top=$(tar -tzf "$tarball" | awk -F/ 'NR == 1 {print $1}')
tar -xzf "$tarball" -C "$dest" --strip-components=1 "$top/include" "$top/library" "$top/LICENSE"
echo "$sha256" > "$stamp"
echo "fetch-mbedtls-source: unpacked to ${dest#$root/}"
