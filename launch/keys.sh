#!/usr/bin/env bash
# usage: swarm keys DIR --agents N [OPTIONS]      (launch/keys.sh)
#
# DDS Security credentials of one swarm, made with openssl: an identity CA, a
# permissions CA, the governance, and per process a certificate, a key and permissions.
#
#   --agents N          team size: issues world, agent-1 .. agent-N and observer
#   --only NAME         (re)issue only this process's certificate, key and permissions
#                       (world, agent-<i>, observer); the CAs and governance are kept
#   --not-before T      start of validity of what is issued, UTC YYYYMMDDHHMMSSZ
#                       (default: now - 1 h, so hosts with slightly different clocks agree)
#   --not-after T       end of validity, UTC YYYYMMDDHHMMSSZ (default: --days from now)
#   --days D            validity in days when --not-after is not given (default 365)
#   --help, -h          this help
#
# Layout (docs/DEPLOYMENT.md "DDS Security"):
#   DIR/identity_ca.pem, DIR/permissions_ca.pem   the two CA certificates (public)
#   DIR/governance.p7s                            governance, S/MIME-signed by the permissions CA
#   DIR/<name>/cert.pem, key.pem                  identity of process <name>, signed by the identity CA
#   DIR/<name>/permissions.p7s                    its permissions, S/MIME-signed by the permissions CA
#   DIR/ca/                                       the CA private keys: keep them off the fleet
#   (*.xml beside each *.p7s: the unsigned text, for reading)
# An existing DIR/ca is reused (a rotation issues new process credentials under the same
# CAs); delete DIR to start from new CAs. A process finds its files by its name:
# swarm-world --secure DIR uses DIR/world, swarm-agent --id 3 --secure DIR uses DIR/agent-3.
set -euo pipefail

prog=${SWARM_PROG:-keys.sh}
die() {
  echo "$prog: error: $*" >&2
  exit 2
}
usage() { sed -n '2,/^set -euo pipefail$/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//'; }

# Subject names: Fast DDS compares a permissions grant's <subject_name> with the
# certificate's subject in RFC 2253 order (most specific first), so the one string below
# is both the -subj of the certificate (reversed, OpenSSL's /A=../B=.. form) and the grant.
readonly ORG=swarmsearch
subject_rfc2253() { echo "CN=$1,O=$ORG"; }
subject_openssl() { echo "/O=$ORG/CN=$1"; }

# The access table: one line per topic. Adding a topic is adding a line.
#   topic (with {i} = the agent id) | partition (default = the default partition,
#   mission = swarm.mission.<world id>) | who publishes | who subscribes
# Roles: world, agent (agent {i} for its own id), agents (every agent, any {i}), observer.
read -r -d '' ACCESS_TABLE <<'EOF' || true
swarm/mission          default  world         agents observer
swarm/status           mission  world agents  world agents observer
swarm/uav/{i}/sensor   mission  world         agent observer
swarm/share            mission  agents        world observer
swarm/relay            mission  world         agents observer
swarm/command          mission  agents        world observer
swarm/ground_truth     mission  world         observer
swarm/maps             mission  world         observer
EOF

dir=""
agents=""
only=""
not_before=""
not_after=""
days=365
while (($#)); do
  case $1 in
    --agents) agents=${2:-}; shift 2 || die "--agents needs a value" ;;
    --only) only=${2:-}; shift 2 || die "--only needs a value" ;;
    --not-before) not_before=${2:-}; shift 2 || die "--not-before needs a value" ;;
    --not-after) not_after=${2:-}; shift 2 || die "--not-after needs a value" ;;
    --days) days=${2:-}; shift 2 || die "--days needs a value" ;;
    -h | --help) usage; exit 0 ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) [[ -z $dir ]] || die "one DIR only (got $dir and $1)"; dir=$1; shift ;;
  esac
done
[[ -n $dir ]] || die "missing DIR (see --help)"
[[ $agents =~ ^[1-9][0-9]{0,2}$ ]] || die "--agents '$agents': expected an integer 1..999"
[[ $days =~ ^[1-9][0-9]*$ ]] || die "--days '$days': expected a positive integer"
stamp_re='^[0-9]{14}Z$'
[[ -z $not_before ]] && not_before=$(date -u -d '-1 hour' +%Y%m%d%H%M%SZ)
[[ -z $not_after ]] && not_after=$(date -u -d "+$days days" +%Y%m%d%H%M%SZ)
[[ $not_before =~ $stamp_re ]] || die "--not-before '$not_before': expected YYYYMMDDHHMMSSZ (UTC)"
[[ $not_after =~ $stamp_re ]] || die "--not-after '$not_after': expected YYYYMMDDHHMMSSZ (UTC)"
[[ $not_before < $not_after ]] || die "--not-before $not_before is not before --not-after $not_after"
command -v openssl >/dev/null || die "openssl not found (Debian package openssl)"

names=(world observer)
for ((i = 1; i <= agents; i++)); do names+=("agent-$i"); done
if [[ -n $only ]]; then
  printf '%s\n' "${names[@]}" | grep -qx -- "$only" || die "--only '$only': not one of world, observer, agent-1..agent-$agents"
  names=("$only")
fi

mkdir -p "$dir/ca"
chmod 700 "$dir/ca"
ca=$dir/ca
# XML date of a YYYYMMDDHHMMSSZ stamp (permissions <validity>)
xml_date() { echo "${1:0:4}-${1:4:2}-${1:6:2}T${1:8:2}:${1:10:2}:${1:12:2}"; }

# openssl ca keeps its database in DIR/ca/<name>.db; -startdate/-enddate set validity.
ca_conf() {  # caname
  cat <<EOF
[ ca ]
default_ca = this
[ this ]
dir = $ca
database = $ca/$1.index
serial = $ca/$1.serial
new_certs_dir = $ca/$1.issued
certificate = $dir/$1.pem
private_key = $ca/$1.key
default_md = sha256
policy = anything
unique_subject = no
copy_extensions = none
[ anything ]
organizationName = optional
commonName = supplied
[ leaf ]
basicConstraints = CA:FALSE
keyUsage = digitalSignature, keyAgreement
[ root ]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
EOF
}

make_ca() {  # caname CN
  local n=$1
  [[ -f $ca/$n.key && -f $dir/$n.pem ]] && return 0
  mkdir -p "$ca/$n.issued"
  : >"$ca/$n.index"
  openssl rand -hex 8 >"$ca/$n.serial"
  ca_conf "$n" >"$ca/$n.cnf"
  # ECDSA P-256: the signature algorithm Fast DDS's builtin plugins accept for CAs.
  openssl ecparam -name prime256v1 -genkey -noout -out "$ca/$n.key" 2>/dev/null
  openssl req -new -key "$ca/$n.key" -subj "$(subject_openssl "$2")" -out "$ca/$n.csr"
  # The CAs are valid 10 years from --not-before: leaf expiry is what tests and rotation use.
  openssl ca -batch -config "$ca/$n.cnf" -selfsign -keyfile "$ca/$n.key" -extensions root \
    -startdate "$not_before" -enddate "$(date -u -d '+3650 days' +%Y%m%d%H%M%SZ)" \
    -in "$ca/$n.csr" -out "$dir/$n.pem" -notext 2>/dev/null ||
    die "openssl could not issue the $n certificate"
}

smime_sign() {  # in.xml out.p7s
  openssl smime -sign -in "$1" -text -out "$2" -signer "$dir/permissions_ca.pem" -inkey "$ca/permissions_ca.key" ||
    die "openssl smime could not sign $1"
}

governance_xml() {
  cat <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<!-- swarmsearch governance (launch/keys.sh; docs/DEPLOYMENT.md "DDS Security").
     Every domain: only authenticated participants with valid permissions join; discovery and
     liveliness are encrypted; the mission's topics are encrypted (data) and signed (metadata:
     heartbeats and acknowledgements), the ground truth is signed, not encrypted (simulator
     instrumentation that exists only in simulation: its integrity matters, its secrecy does
     not), anything else is access-controlled by the permissions (default deny). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>swarm/ground_truth</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>SIGN</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
}

# topics_of ROLE ID COLUMN: the topic names ROLE (world, agent, observer) may use in
# COLUMN (3 publish, 4 subscribe), grouped by partition: lines "partition topic".
topics_of() {
  local role=$1 id=$2 col=$3
  awk -v role="$role" -v id="$id" -v col="$col" '
    NF == 0 { next }
    {
      n = split($0, c, /  +/)          # columns are separated by two or more spaces
      if (n < 4) { print "bad access table line: " $0 > "/dev/stderr"; exit 1 }
      topic = c[1]; part = c[2]; k = split(c[col], who, / /)
      for (j = 1; j <= k; j++) {
        w = who[j]
        if (role == "agent" && w == "agent") { t = topic; gsub(/\{i\}/, id, t); print part, t }
        else if (role == "agent" && w == "agents") { t = topic; gsub(/\{i\}/, "*", t); print part, t }
        else if (role != "agent" && w == role) { t = topic; gsub(/\{i\}/, "*", t); print part, t }
      }
    }' <<<"$ACCESS_TABLE" | sort -u
}

# <publish>/<subscribe> blocks: one per partition kind, each with its topics.
criteria_xml() {  # tag role id col
  local tag=$1 lines part
  lines=$(topics_of "$2" "$3" "$4")
  [[ -n $lines ]] || return 0
  for part in default mission; do
    local topics
    topics=$(awk -v p="$part" '$1 == p {print "            <topic>" $2 "</topic>"}' <<<"$lines")
    [[ -n $topics ]] || continue
    echo "        <$tag>"
    echo "          <topics>"
    echo "$topics"
    echo "          </topics>"
    # No <partitions> element means the default partition only (DDS Security 9.4.1.3).
    if [[ $part == mission ]]; then
      echo "          <partitions><partition>swarm.mission.*</partition></partitions>"
    fi
    echo "        </$tag>"
  done
}

permissions_xml() {  # name
  local name=$1 role id=0
  case $name in
    world) role=world ;;
    observer) role=observer ;;
    agent-*) role=agent id=${name#agent-} ;;
  esac
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- permissions of $name (launch/keys.sh): generated from its access table -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$(subject_rfc2253 "$name")</subject_name>
      <validity>
        <not_before>$(xml_date "$not_before")</not_before>
        <not_after>$(xml_date "$not_after")</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
$(criteria_xml publish "$role" "$id" 3)
$(criteria_xml subscribe "$role" "$id" 4)
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

make_ca identity_ca "swarmsearch identity CA"
make_ca permissions_ca "swarmsearch permissions CA"
if [[ -z $only || ! -f $dir/governance.p7s ]]; then
  governance_xml >"$dir/governance.xml"
  smime_sign "$dir/governance.xml" "$dir/governance.p7s"
fi

for name in "${names[@]}"; do
  d=$dir/$name
  mkdir -p "$d"
  openssl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem.new" 2>/dev/null
  chmod 600 "$d/key.pem.new"
  openssl req -new -key "$d/key.pem.new" -subj "$(subject_openssl "$name")" -out "$ca/$name.csr"
  openssl ca -batch -config "$ca/identity_ca.cnf" -extensions leaf -startdate "$not_before" -enddate "$not_after" \
    -in "$ca/$name.csr" -out "$d/cert.pem.new" -notext 2>/dev/null || die "openssl could not issue the certificate of $name"
  mv "$d/key.pem.new" "$d/key.pem"
  mv "$d/cert.pem.new" "$d/cert.pem"
  permissions_xml "$name" | sed '/^$/d' >"$d/permissions.xml"
  smime_sign "$d/permissions.xml" "$d/permissions.p7s"
done
chmod 644 "$dir"/*.pem
echo "$prog: ${#names[@]} credential set(s) in $dir (valid $not_before .. $not_after)" >&2
