# Shared by the shell tests that start DDS servers: claim_test_domain SALT sets
# CLAIMED_DOMAIN to a DDS domain in [10, 230) that no other test process on this
# machine holds. It takes an exclusive flock on
# ${TMPDIR:-/tmp}/vertebra-test-domain-<domain>.lock, the same files as TestDomain
# in test/service/service_test_support.h; the descriptor stays open in this shell
# (and in the processes it starts), so the claim lasts until they exit.
claim_test_domain() {
  local start=$((($$ * 13 + $1) % 220)) k d fd
  for ((k = 0; k < 220; ++k)); do
    d=$((10 + (start + k) % 220))
    exec {fd}>>"${TMPDIR:-/tmp}/vertebra-test-domain-$d.lock" || continue
    if flock -n "$fd"; then
      CLAIMED_DOMAIN=$d
      return 0
    fi
    exec {fd}>&-
  done
  echo "no free DDS test domain (every lock in ${TMPDIR:-/tmp} is held)" >&2
  return 1
}
