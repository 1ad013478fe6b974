#!/usr/bin/env python3
"""sniff_rtps.py SECONDS DOMAIN [WORD...]: count the RTPS packets of one DDS domain on every
interface of this host (raw socket: root) and how many contain each WORD (default: the
mission's YAML text and topic names). A manual check of DDS Security (docs/DEPLOYMENT.md):
run it beside a mission with the UDP profile, plain and --secure, e.g.

  python3 tests/integration/sniff_rtps.py 12 124 & sleep 2
  SWARM_QOS_FILE=common/dds/profiles/udp.xml launch/run_mission.sh scenario1 --domain 124 --secure keys/

Only UDP destination ports of the domain (7400 + 250 * DOMAIN .. + 249) are looked at;
shared memory (the default profile on one host) is not visible here."""
import socket
import sys
import time

seconds, domain = float(sys.argv[1]), int(sys.argv[2])
words = [w.encode() for w in sys.argv[3:]] or [b"scenario1", b"grid:", b"swarm/share", b"swarm/relay"]
lo = 7400 + 250 * domain
s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(3))  # ETH_P_ALL
s.settimeout(0.5)
hits = {w.decode(): 0 for w in words}
packets = 0
end = time.time() + seconds
while time.time() < end:
    try:
        data = s.recv(70000)
    except socket.timeout:
        continue
    if len(data) < 42 or data[12:14] != b"\x08\x00" or data[23] != 17:  # IPv4, UDP
        continue
    ihl = (data[14] & 15) * 4
    port = int.from_bytes(data[14 + ihl + 2:14 + ihl + 4], "big")
    if not lo <= port < lo + 250 or b"RTPS" not in data[:80]:
        continue
    packets += 1
    for w in words:
        hits[w.decode()] += w in data
print("rtps_packets", packets, "packets_containing", hits)
