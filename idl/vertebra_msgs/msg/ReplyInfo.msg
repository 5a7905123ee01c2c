# First member of every Vertebra service response: who answered and the
# service-layer status.
string server_name
# "<server participant GUID prefix>/<server name>", unique on the domain.
string server_instance
# vertebra::StatusCode value; 0 = ok (the service's own "code" tells the outcome).
int32 status
# Empty when status == 0.
string error
