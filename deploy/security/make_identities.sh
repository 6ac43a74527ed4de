#!/usr/bin/env bash
# Makes the DDS Security files of one truav run (see docs/security.md):
#
#   make_identities.sh DIR DOMAIN TAG NAME...
#
#   DIR     the run's security directory (created; e.g. <run-dir>/security)
#   DOMAIN  the run's DDS domain id (governance and permissions cover this id only)
#   TAG     the run tag (topic names are truav/<TAG>/<kind>)
#   NAME    one identity per process: learner, actor-<i>, monitor[-<x>]; the prefix decides what
#           the process may publish and subscribe
#
# Writes:
#   DIR/ca.pem, DIR/ca_key.pem          the run's CA (identity CA and permissions CA in one)
#   DIR/identities/NAME.pem, NAME_key.pem  one EC P-256 key and certificate signed by the CA
#   DIR/governance.xml/.p7s              protected discovery, encrypted data, access control
#   DIR/permissions.xml/.p7s             one grant per identity, only its own topics
#   DIR/NAME.xml                         a Cyclone DDS configuration with NAME's <Security> block,
#                                        to append to the base one in CYCLONEDDS_URI
#
# Idempotent: an existing CA and identities (valid for at least another day) are kept; new
# names are added; governance and permissions are rewritten and re-signed for every identity
# in DIR/identities. Keys are mode 600. Certificates and permissions are valid from now for
# TRUAV_SECURITY_DAYS days (default 30). TRUAV_RTPS_PROTECTION (ENCRYPT, SIGN or NONE; default
# ENCRYPT) sets the protection of whole RTPS messages.
set -euo pipefail

die() { echo "make_identities.sh: $*" >&2; exit 1; }

[ $# -ge 4 ] || die "usage: make_identities.sh DIR DOMAIN TAG NAME..."
dir=$1 domain=$2 tag=$3
shift 3
days=${TRUAV_SECURITY_DAYS:-30}
rtps=${TRUAV_RTPS_PROTECTION:-ENCRYPT}

command -v openssl >/dev/null 2>&1 || die "openssl not found (install the openssl package)"
[[ $domain =~ ^[0-9]+$ ]] && [ "$domain" -le 230 ] || die "DOMAIN must be 0..230 (got '$domain')"
[[ $tag =~ ^[A-Za-z0-9_]{1,64}$ ]] || die "TAG must be [A-Za-z0-9_]{1,64} (got '$tag')"
[[ $days =~ ^[0-9]+$ ]] && [ "$days" -ge 1 ] || die "TRUAV_SECURITY_DAYS must be >= 1 (got '$days')"
case $rtps in ENCRYPT|SIGN|NONE) ;; *) die "TRUAV_RTPS_PROTECTION must be ENCRYPT, SIGN or NONE";; esac
for name in "$@"; do
  [[ $name =~ ^(learner|actor-[0-9]+|monitor(-[A-Za-z0-9_]+)?)$ ]] ||
    die "identity name must be learner, actor-<i> or monitor[-<x>] (got '$name')"
done

mkdir -p "$dir/identities" 2>/dev/null || die "$dir: cannot create directory"
dir=$(cd "$dir" && pwd)
[ -w "$dir" ] && [ -w "$dir/identities" ] || die "$dir: not writable"
# The paths go into XML and into CYCLONEDDS_URI (comma-separated sources).
[[ $dir =~ [,\<\>\&\"\'] ]] && die "$dir: the path must not contain , < > & or quotes"
umask 077

ossl() {  # openssl with its output kept for the error message
  local out
  out=$(openssl "$@" 2>&1) || die "openssl $1 failed: $out"
}

# Reuse a certificate only when it is still valid for a day.
fresh() { [ -s "$1" ] && openssl x509 -in "$1" -noout -checkend 86400 >/dev/null 2>&1; }

ca=$dir/ca.pem ca_key=$dir/ca_key.pem
if ! fresh "$ca" || [ ! -s "$ca_key" ]; then
  rm -f "$dir"/identities/*.pem
  ossl ecparam -name prime256v1 -genkey -noout -out "$ca_key"
  ossl req -x509 -new -key "$ca_key" -sha256 -days "$days" -out "$ca" \
    -subj "/O=truav/OU=run $tag/CN=truav run CA"
fi
chmod 600 "$ca_key"

for name in "$@"; do
  cert=$dir/identities/$name.pem key=$dir/identities/${name}_key.pem
  if fresh "$cert" && [ -s "$key" ]; then continue; fi
  ossl ecparam -name prime256v1 -genkey -noout -out "$key"
  ossl req -new -key "$key" -sha256 -out "$dir/identities/$name.csr" \
    -subj "/O=truav/OU=run $tag/CN=$name"
  ossl x509 -req -in "$dir/identities/$name.csr" -CA "$ca" -CAkey "$ca_key" -sha256 \
    -set_serial "0x$(openssl rand -hex 16)" -days "$days" -out "$cert"
  rm -f "$dir/identities/$name.csr"
  chmod 600 "$key"
  chmod 644 "$cert"
done
chmod 644 "$ca"

topic() { echo "truav/$tag/$1"; }
topics_xml() {  # <topics> with the given kinds
  echo "          <topics>"
  for kind in "$@"; do echo "            <topic>$(topic "$kind")</topic>"; done
  echo "          </topics>"
}

not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

cat > "$dir/governance.xml" <<GOV
<?xml version="1.0" encoding="utf-8"?>
<!-- truav run $tag, domain $domain: made by deploy/security/make_identities.sh -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id>$domain</id>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>$rtps</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>truav/$tag/*</topic_expression>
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
GOV

{
  cat <<HEAD
<?xml version="1.0" encoding="utf-8"?>
<!-- truav run $tag, domain $domain: made by deploy/security/make_identities.sh -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
HEAD
  for cert in "$dir"/identities/*.pem; do
    case $cert in *_key.pem) continue;; esac
    name=$(basename "$cert" .pem)
    case $name in
      learner) pub=(weights learner_metrics) sub=(segments actor_status);;
      actor-*) pub=(segments actor_status) sub=(weights);;
      monitor*) pub=() sub=(actor_status learner_metrics);;
      *) continue;;
    esac
    subject=$(openssl x509 -in "$cert" -noout -subject -nameopt RFC2253)
    subject=${subject#subject=}
    echo "    <grant name=\"$name\">"
    echo "      <subject_name>$subject</subject_name>"
    echo "      <validity>"
    echo "        <not_before>$not_before</not_before>"
    echo "        <not_after>$not_after</not_after>"
    echo "      </validity>"
    echo "      <allow_rule>"
    echo "        <domains>"
    echo "          <id>$domain</id>"
    echo "        </domains>"
    if [ ${#pub[@]} -gt 0 ]; then
      echo "        <publish>"
      topics_xml "${pub[@]}"
      echo "        </publish>"
    fi
    echo "        <subscribe>"
    topics_xml "${sub[@]}"
    echo "        </subscribe>"
    echo "      </allow_rule>"
    echo "      <default>DENY</default>"
    echo "    </grant>"
  done
  cat <<TAIL
  </permissions>
</dds>
TAIL
} > "$dir/permissions.xml"

for doc in governance permissions; do
  ossl smime -sign -text -in "$dir/$doc.xml" -out "$dir/$doc.p7s" -signer "$ca" -inkey "$ca_key"
  chmod 644 "$dir/$doc.xml" "$dir/$doc.p7s"
done

for name in "$@"; do
  cat > "$dir/$name.xml" <<CFG
<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security for '$name' of truav run $tag (domain $domain). Append to the base
     configuration: CYCLONEDDS_URI=file:///path/to/base.xml,file://$dir/$name.xml -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <Security>
      <Authentication>
        <IdentityCA>file:$ca</IdentityCA>
        <IdentityCertificate>file:$dir/identities/$name.pem</IdentityCertificate>
        <PrivateKey>file:$dir/identities/${name}_key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <PermissionsCA>file:$ca</PermissionsCA>
        <Governance>file:$dir/governance.p7s</Governance>
        <Permissions>file:$dir/permissions.p7s</Permissions>
      </AccessControl>
    </Security>
  </Domain>
</CycloneDDS>
CFG
  chmod 644 "$dir/$name.xml"
done
