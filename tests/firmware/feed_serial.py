# Feed a byte stream to QEMU's serial socket and collect what the firmware sends back.
# Usage: feed_serial.py PORT STREAM OUT  (a test helper; the build itself needs no Python)
import socket, sys, time
port, stream, out_path = int(sys.argv[1]), sys.argv[2], sys.argv[3]
s = None
for _ in range(200):
    try:
        s = socket.create_connection(("127.0.0.1", port))
        break
    except OSError:
        time.sleep(0.05)
if s is None:
    sys.exit("feed_serial: no connection")
data = open(stream, "rb").read()
out = bytearray()
# wait for the firmware's first bytes (its start-up HEARTBEAT): before that the UART is not
# enabled and QEMU drops what it receives
s.settimeout(120)
first = s.recv(65536)
if not first:
    sys.exit("feed_serial: the firmware closed the connection")
out += first
s.settimeout(0.02)
i = 0
while True:
    if i < len(data):
        s.sendall(data[i:i + 256])
        i += 256
    try:
        b = s.recv(65536)
        if not b:
            break
        out += b
    except socket.timeout:
        pass
    except OSError:
        break
open(out_path, "wb").write(out)
