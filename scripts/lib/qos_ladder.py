#!/usr/bin/env python3
"""QoS profile files for scripts/bench-qos-ladder: Fast DDS's defaults for a reliable
topic, then the project's telemetry settings added one at a time (each file holds
every step before it), then, on top of the project's profile, the levers it does not
use. Each file defines what uavrelay-dds-latency loads: the participant profile
uavrelay_participant and the telemetry_writer / telemetry_reader profiles.

  qos_ladder.py DIR     writes DIR/<NN>-<name>.xml and prints their names in order
"""
import os
import sys

# (name, what it adds): cumulative, from Fast DDS's defaults to the project's profile.
LADDER = [
    ("defaults", "Fast DDS 2.9 defaults, reliable both ways (built-in SHM and UDP transports, data sharing AUTO, "
                 "volatile, heartbeat 3 s, NACK response 5 ms), with the project's KEEP_LAST 16 (writer) / 256 "
                 "(reader): with the default depth 1 the reader loses samples at 500 Hz and the count never completes"),
    ("udp-only", "+ the UDPv4 transport only (no built-in SHM)"),
    ("data-sharing-off", "+ data sharing OFF"),
    ("transient-local", "+ TRANSIENT_LOCAL durability"),
    ("liveliness", "+ AUTOMATIC liveliness, lease 2 s, announcements 0.5 s"),
    ("heartbeat-50ms", "+ writer heartbeat every 50 ms"),
    ("no-piggyback", "+ heartbeats not piggybacked on data"),
    ("zero-delays", "+ NACK and heartbeat response delays 0 (= the project's telemetry profile)"),
]
# On top of the project's profile, one at a time.
LEVERS = [
    ("ours+shm", "the project's profile with the built-in transports (SHM and UDP)"),
    ("ours+data-sharing", "the project's profile with data sharing AUTO (UDP only)"),
    ("ours+no-positive-acks", "the project's profile with positive ACKs disabled (keep 1 s)"),
    ("ours+async-publish", "the project's profile with ASYNCHRONOUS publishing (Fast DDS's default, and the project's, is "
                           "SYNCHRONOUS: the writer's thread sends)"),
]


def xml(enabled, lever=None):
    on = lambda name: name in enabled
    udp = on("udp-only") and lever != "ours+shm"
    participant = """    <participant profile_name="uavrelay_participant">
      <rtps>
{transports}      </rtps>
    </participant>
""".format(transports=("        <userTransports><transport_id>udp</transport_id></userTransports>\n"
                       "        <useBuiltinTransports>false</useBuiltinTransports>\n") if udp else "")
    transports = ("    <transport_descriptors><transport_descriptor><transport_id>udp</transport_id><type>UDPv4</type>"
                  "</transport_descriptor></transport_descriptors>\n") if udp else ""

    def endpoint(kind):
        writer = kind == "writer"
        topic = ""
        if on("defaults"):  # (the history is part of the start: see LADDER)
            topic = f"      <topic><historyQos><kind>KEEP_LAST</kind><depth>{16 if writer else 256}</depth></historyQos></topic>\n"
        q = ["<reliability><kind>RELIABLE</kind></reliability>"]
        if on("transient-local"):
            q.append("<durability><kind>TRANSIENT_LOCAL</kind></durability>")
        if on("liveliness"):
            ann = "<announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>" if writer else ""
            q.append(f"<liveliness><kind>AUTOMATIC</kind><lease_duration><sec>2</sec><nanosec>0</nanosec></lease_duration>{ann}</liveliness>")
        if on("data-sharing-off") and lever != "ours+data-sharing":
            q.append("<data_sharing><kind>OFF</kind></data_sharing>")
        if writer and on("no-piggyback"):
            q.append("<disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>")
        if writer and lever == "ours+async-publish":
            q.append("<publishMode><kind>ASYNCHRONOUS</kind></publishMode>")
        if lever == "ours+no-positive-acks":
            q.append("<disablePositiveAcks><enabled>true</enabled><duration><sec>1</sec><nanosec>0</nanosec></duration></disablePositiveAcks>")
        times = []
        if writer and on("heartbeat-50ms"):
            times.append("<heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>")
        if on("zero-delays"):
            times.append("<nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>" if writer else
                         "<heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>")
        t = f"      <times>{''.join(times)}</times>\n" if times else ""
        return (f'    <data_{kind} profile_name="telemetry_{kind}">\n{topic}      <qos>{"".join(q)}</qos>\n{t}'
                f"    </data_{kind}>\n")

    return ('<?xml version="1.0" encoding="UTF-8" ?>\n'
            '<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">\n  <profiles>\n'
            f"{transports}{participant}{endpoint('writer')}{endpoint('reader')}  </profiles>\n</dds>\n")


def main(out):
    os.makedirs(out, exist_ok=True)
    enabled = set()
    n = 0
    for name, what in LADDER:
        enabled.add(name)
        path = os.path.join(out, f"{n:02d}-{name}.xml")
        with open(path, "w") as f:
            f.write(xml(enabled))
        print(f"{path}\t{name}\t{what}")
        n += 1
    for name, what in LEVERS:
        path = os.path.join(out, f"{n:02d}-{name}.xml")
        with open(path, "w") as f:
            f.write(xml(enabled, name))
        print(f"{path}\t{name}\t{what}")
        n += 1


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    main(sys.argv[1])
