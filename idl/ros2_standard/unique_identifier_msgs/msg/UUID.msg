# A universally unique identifier (RFC 4122), 16 bytes.
uint8[16] uuid
