#!/usr/bin/env bash
# make-test-certs.sh OUT_DIR: a TEST security setup for Fast DDS's builtin
# plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC). Offline (openssl only);
# idempotent (keeps an existing CA and keys, re-signs the rest). Not for
# production: keys are unencrypted and the CA lives next to them.
#
# Writes to OUT_DIR:
#   ca.pem ca.key                    identity CA = permissions CA (ECDSA prime256v1)
#   server.pem server.key            identity "CN=server,O=Vertebra Test"
#   client.pem client.key            identity "CN=client,O=Vertebra Test"
#   rogue-ca.pem rogue-ca.key        a second, untrusted CA
#   rogue.pem rogue.key              "CN=client,O=Vertebra Test" signed by the rogue CA
#                                    (--identity rogue here: the node fails to start)
#   rogue/                           a complete security dir of the rogue CA (its ca.pem,
#                                    client.pem/key = rogue's, governance/permissions
#                                    signed by it): starts, but trusted peers reject it
#   governance.xml governance.p7s    all domains: join access control, discovery /
#                                    liveliness / RTPS protection ENCRYPT, every topic
#                                    with read/write access control and data ENCRYPT
#   permissions.xml permissions.p7s  server and client may publish / subscribe every
#                                    topic on every domain (0..232)
# Use with vertebra-server / vertebra-client --security OUT_DIR --identity server|client.
set -euo pipefail

if [[ $# -ne 1 ]]; then
  echo "usage: $0 OUT_DIR" >&2
  exit 2
fi
command -v openssl >/dev/null || { echo "$0: openssl not found" >&2; exit 1; }
out=$1
mkdir -p "$out"
cd "$out"

subj_base="/O=Vertebra Test"  # first, so the RFC 2253 subject is "CN=...,O=Vertebra Test"
days=3650

make_key() {  # FILE
  [[ -s $1 ]] || openssl ecparam -name prime256v1 -genkey -noout -out "$1" 2>/dev/null
  chmod 600 "$1"
}

make_ca() {  # NAME CN
  make_key "$1.key"
  if [[ ! -s $1.pem ]]; then
    openssl req -new -x509 -sha256 -key "$1.key" -out "$1.pem" -days "$days" \
      -subj "$subj_base/CN=$2" -addext "basicConstraints=critical,CA:TRUE" \
      -addext "keyUsage=critical,digitalSignature,keyCertSign,cRLSign" 2>/dev/null
  fi
}

make_cert() {  # NAME CN CA
  make_key "$1.key"
  openssl req -new -sha256 -key "$1.key" -subj "$subj_base/CN=$2" -out "$1.csr" 2>/dev/null
  printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$1.ext"
  openssl x509 -req -sha256 -in "$1.csr" -CA "$3.pem" -CAkey "$3.key" -set_serial "0x$(openssl rand -hex 8)" \
    -days "$days" -extfile "$1.ext" -out "$1.pem" 2>/dev/null
  rm -f "$1.csr" "$1.ext"
}

make_ca ca "Vertebra Test CA"
make_ca rogue-ca "Rogue CA"
make_cert server server ca
make_cert client client ca
make_cert rogue client rogue-ca

cat >governance.xml <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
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
EOF

grant() {  # NAME CN
  cat <<EOF
    <grant name="$1_grant">
      <subject_name>CN=$2,O=Vertebra Test</subject_name>
      <validity>
        <not_before>2020-01-01T00:00:00</not_before>
        <not_after>2036-01-01T00:00:00</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>232</max></id_range>
        </domains>
        <publish>
          <topics><topic>*</topic></topics>
          <partitions><partition>*</partition></partitions>
        </publish>
        <subscribe>
          <topics><topic>*</topic></topics>
          <partitions><partition>*</partition></partitions>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
EOF
}

{
  cat <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
EOF
  grant server server
  grant client client
  cat <<'EOF'
  </permissions>
</dds>
EOF
} >permissions.xml

for doc in governance permissions; do
  openssl smime -sign -text -in "$doc.xml" -out "$doc.p7s" -signer ca.pem -inkey ca.key 2>/dev/null
done
openssl verify -CAfile ca.pem server.pem client.pem >/dev/null

mkdir -p rogue
cp rogue-ca.pem rogue/ca.pem
cp rogue.pem rogue/client.pem
cp rogue.key rogue/client.key
cp governance.xml permissions.xml rogue/
for doc in governance permissions; do
  openssl smime -sign -text -in "rogue/$doc.xml" -out "rogue/$doc.p7s" -signer rogue-ca.pem -inkey rogue-ca.key \
    2>/dev/null
done
echo "$0: wrote test CA, server/client/rogue certificates, governance.p7s and permissions.p7s to $(pwd)"
