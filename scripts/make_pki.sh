#!/usr/bin/env bash
# Makes the DDS Security files of one APSCR link: an identity CA and a separate permissions CA
# (one shared CA would accept a participant's self-signed permissions: CVE-2023-24011, not
# fixed in Debian's Cyclone DDS 0.10.2), a certificate and key per participant, the governance
# (every apscr_ topic encrypted, no unauthenticated participant) and the permissions (per role)
# signed by the permissions CA.
#
# Usage: scripts/make_pki.sh DIR NAME:ROLE [NAME:ROLE ...]
#   ROLE robot     publishes and subscribes every apscr_ topic (the robot)
#   ROLE operator  publishes and subscribes every apscr_ topic (a station that commands)
#   ROLE observer  subscribes only: it sees everything and can command nothing
# Example: scripts/make_pki.sh /etc/apscr/pki robot:robot bay2-station:operator office:observer
# Then: apscr-onboard --sim --security /etc/apscr/pki --security-identity robot
#       apscr-station --security /etc/apscr/pki --security-identity bay2-station
# DIR gets identity_ca.pem, permissions_ca.pem, governance.p7s, permissions.p7s and
# NAME_cert.pem / NAME_key.pem per participant; the two CA keys (*_ca_key.pem) belong offline.
set -euo pipefail

if [ "$#" -lt 2 ]; then
  sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'
  exit 2
fi
dir="$1"
shift
for spec in "$@"; do
  name="${spec%%:*}"
  role="${spec#*:}"
  if [ -z "$name" ] || [ "$name" = "$spec" ] || ! [[ "$name" =~ ^[A-Za-z0-9._-]+$ ]]; then
    echo "make_pki: '$spec' is not NAME:ROLE (NAME of letters, digits, '.', '_' or '-')" >&2
    exit 2
  fi
  case "$role" in robot | operator | observer) ;; *)
    echo "make_pki: '$spec': the role must be robot, operator or observer, not '$role'" >&2
    exit 2
    ;;
  esac
done
command -v openssl >/dev/null || { echo "make_pki: openssl is not installed (scripts/bootstrap.sh)" >&2; exit 2; }
mkdir -p "$dir"
cd "$dir"
quiet() { "$@" >/dev/null 2>&1 || { echo "make_pki: failed: $*" >&2; exit 1; }; }

ca() {  # ca FILE_PREFIX "Common Name"
  [ -f "$1.pem" ] && return
  quiet openssl ecparam -name prime256v1 -genkey -noout -out "$1_key.pem"
  quiet openssl req -x509 -new -key "$1_key.pem" -sha256 -days 3650 -subj "/C=NL/O=APSCR/CN=$2" -out "$1.pem"
}
ca identity_ca "APSCR Identity CA"
ca permissions_ca "APSCR Permissions CA"

now="$(date -u +%Y-%m-%dT%H:%M:%S)"
until="$(date -u -d '+10 years' +%Y-%m-%dT%H:%M:%S)"
grants=""
for spec in "$@"; do
  name="${spec%%:*}"
  role="${spec#*:}"
  quiet openssl ecparam -name prime256v1 -genkey -noout -out "${name}_key.pem"
  quiet openssl req -new -key "${name}_key.pem" -subj "/C=NL/O=APSCR/OU=$role/CN=$name" -out "${name}.csr"
  quiet openssl x509 -req -in "${name}.csr" -CA identity_ca.pem -CAkey identity_ca_key.pem -CAcreateserial \
    -sha256 -days 3650 -out "${name}_cert.pem"
  rm -f "${name}.csr"
  subject="$(openssl x509 -in "${name}_cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
  publish=""
  if [ "$role" != observer ]; then
    publish="<publish><topics><topic>apscr_*</topic></topics><partitions><partition>*</partition></partitions></publish>"
  fi
  grants+="
    <grant name=\"${name}\">
      <subject_name>${subject}</subject_name>
      <validity><not_before>${now}</not_before><not_after>${until}</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        ${publish}
        <subscribe><topics><topic>apscr_*</topic></topics><partitions><partition>*</partition></partitions></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>"
done
# Grants of participants made earlier in DIR are kept: a new station does not void the others.
if [ -f permissions.grants ]; then
  for spec in "$@"; do
    name="${spec%%:*}"
    pattern="$(printf '%s' "$name" | sed 's/\./\\./g')"
    sed -i "/<grant name=\"${pattern}\">/,/<\/grant>/d" permissions.grants
  done
fi
printf '%s' "$grants" >> permissions.grants

cat > governance.xml <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
{
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
XML
  cat permissions.grants
  printf '\n  </permissions>\n</dds>\n'
} > permissions.xml
# Clear-signed S/MIME with -text: the form Cyclone's access control reads.
quiet openssl smime -sign -text -in governance.xml -out governance.p7s -signer permissions_ca.pem -inkey permissions_ca_key.pem
quiet openssl smime -sign -text -in permissions.xml -out permissions.p7s -signer permissions_ca.pem -inkey permissions_ca_key.pem
chmod 600 ./*_key.pem
echo "make_pki: $dir: $(grep -c '<grant ' permissions.xml) participant(s): $(grep -o 'grant name="[^"]*"' permissions.xml | sed 's/grant name=//; s/"//g' | tr '\n' ' ')"
