# vertebra-server configuration (keys: PlanServerConfig in
# include/vertebra/service/plan_server.h). `--domain` and `--name` on the
# command line override domain and name.
name: vertebra-1              # server name on the domain; unique per server process
domain: 0                     # DDS domain id (0..232)
robots:                       # robot ids (config/robots/<id>.yaml) loaded at start-up
  - spot_articulated
  - spot_rigid
  - a1
  - go1
  - anymal_c
  - mini_cheetah
  - sparc_spined_dog
workers: 0                    # solver worker threads; 0: number of cores
queue_capacity: 16            # requests waiting for a worker; beyond that "busy" (code 5)
default_deadline_s: 300       # deadline of a request with deadline_s = 0
threads_per_job: 1            # Ceres threads per solve (caps the request's options.threads)
announce_ms: 200              # server announcement period
warm_start_cache: 4           # solved plans kept per client and robot for warm starts by id (0: none)
warm_start_clients: 16        # client/robot pairs kept (least recently used dropped first)
profiles_file: fastdds_profiles.xml   # relative to this file
participant_profile: vertebra_loopback
# DDS Security (builtin PKI-DH / Access-Permissions / AES-GCM-GMAC; idl/README.md
# "Security"). dir: a directory written by tools/make-test-certs.sh (relative to
# this file); identity: the certificate name in it. Off when absent or null.
# `--security DIR --identity NAME` on the command line override it.
security: null
# security:
#   dir: /path/to/certs
#   identity: server
