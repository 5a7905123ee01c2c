# Published by every live Vertebra server on rt/vertebra/service_servers
# (ROS 2 topic vertebra/service_servers), one sample per service it serves,
# every announce_period_ms and whenever the set of matched request writers
# changes. announce_period_ms == 0 withdraws the server (it shuts down).
# e.g. "vertebra/ik"
string service_name
string server_name
string server_instance
# GUID of the server's request reader and reply writer.
string request_reader
string reply_writer
uint32 announce_period_ms
# Counts this instance's announcements from 0.
uint64 announcement_count
# For diagnostics only.
int32 process_id
# Load: requests waiting for a worker, workers solving, worker threads.
uint32 queue_length
uint32 workers_busy
uint32 workers
# Request writers (clients) this server's request reader has matched, and
# when each was matched (s since the Unix epoch, system clock): the input of
# the rule that picks the one server answering an untargeted request
# (idl/README.md, "Load sharing").
string[] request_writers
float64[] request_writers_since
