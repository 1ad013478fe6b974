#!/usr/bin/env bash
# The transport profile files (common/dds/profiles/*.xml) replace swarm_qos.xml when
# given to the executables, so each must define every profile name of swarm_qos.xml,
# with the same QoS (apart from the transport, discovery and data-sharing settings).
#
#   profiles_test.sh SWARM_QOS_XML PROFILE_XML...
set -u
(($# >= 2)) || { echo "usage: $0 SWARM_QOS_XML PROFILE_XML..." >&2; exit 2; }
ref=$1
shift
names() { grep -o 'profile_name="[^"]*"' "$1" | sort; }
# The QoS of the writer/reader profiles, without comments, data sharing and blanks.
qos() {
  sed -n '/<data_writer\|<data_reader/,/<\/data_writer>\|<\/data_reader>/p' "$1" |
    perl -0pe 's/<!--.*?-->//gs' | grep -v '<data_sharing>' | sed 's/^ *//; /^$/d'
}
status=0
for f in "$@"; do
  missing=$(comm -23 <(names "$ref") <(names "$f"))
  if [[ -n $missing ]]; then
    echo "FAIL: $f lacks $(echo "$missing" | tr '\n' ' ')" >&2
    status=1
  fi
  if ! diff <(qos "$ref") <(qos "$f") >/dev/null; then
    echo "FAIL: the writer/reader QoS of $f differ from $ref:" >&2
    diff <(qos "$ref") <(qos "$f") | head -n 20 >&2
    status=1
  fi
  n=$(grep -c '<data_sharing><kind>OFF</kind></data_sharing>' "$f")
  w=$(grep -c '<data_writer\|<data_reader' "$f")
  if ((n != w)); then
    echo "FAIL: $f: data sharing OFF in $n of $w writer/reader profiles" >&2
    status=1
  fi
  grep -q '<useBuiltinTransports>false</useBuiltinTransports>' "$f" || { echo "FAIL: $f keeps the builtin (SHM) transport" >&2; status=1; }
  ((status == 0)) && echo "ok: $f ($(names "$f" | wc -l) profiles)"
done
((status == 0)) && echo PASS
exit "$status"
