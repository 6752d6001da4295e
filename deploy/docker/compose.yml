# A refereed match in containers: the sim server, the RefBox emulator (automatic referee), team
# A's base station and two robot daemons, each its own container on a private bridge network.
# Fixed addresses, because the RefBox knows a team by its base station's address (teams.json)
# and zenoh is given explicit endpoints: multicast scouting is off (the built-in config), gossip
# through the sim builds the mesh. The team shares its worldmodel on the team's UDP multicast
# group (224.16.32.127:7450, TTL 1) on each container's eth0, as robots do on a field.
#
# The network is not `internal`: docker's isolation rule for internal networks drops every
# frame whose destination lies outside the subnet (`-i br-… ! -d 10.77.0.0/24 -j DROP` in
# DOCKER-ISOLATION-STAGE-1; bridged frames pass iptables here, bridge-nf-call-iptables = 1),
# and a multicast group always does. Instead masquerading is off, so nothing from the network
# is NATed onto the host's uplink, the group's TTL of 1 keeps every datagram on the bridge, and
# every process has explicit 10.77.0.x endpoints and nothing else to talk to.
#
# Drop a share of one robot's team datagrams, from the host (nft in its namespace via nsenter):
#   deploy/netns-team.sh drop-container <project>-robot-a2-1 30
# Look at the live bus with zenoh-cli from the host (README, "In containers"):
#   zenoh --mode client --connect tcp/10.77.0.2:7447 --cfg 'scouting/multicast/enabled:false' \
#     get 'dynpush/team/A/*/share'
#
#   deploy/docker/build-image.sh
#   docker-compose -f deploy/docker/compose.yml up --abort-on-container-exit --exit-code-from sim
#
# The match ends 2.5 s after the push play is decided; the sim prints its summary (JSON) last.
# Team keys: each team's shares and referee frames are sealed with its secret when
# DYNPUSH_TEAM_KEY_A (and _B) are set in the shell that runs compose, e.g.
#   export DYNPUSH_TEAM_KEY_A=$(head -c32 /dev/urandom | xxd -p -c64)
# and unauthenticated (as each process says at start) when they are not.
version: "2.4"

x-robot: &robot
  image: dynpush:local
  depends_on: [sim, basestation-a]
  stop_signal: SIGTERM

services:
  sim:
    image: dynpush:local
    command: [sim, --scenario, /scenarios/push-no-obstacles.toml,
              --listen, "tcp/10.77.0.2:7447", --duration, "18", --end-when-decided, "2.5", --json]
    networks: { teamnet: { ipv4_address: 10.77.0.2 } }

  refbox:
    image: dynpush:local
    depends_on: [sim]
    command: [refbox, --auto, --field, msl2014, --bind, 10.77.0.3,
              --teams, /etc/dynpush-teams.json, --control-port, "0",
              --connect, "tcp/10.77.0.2:7447", --listen, "tcp/10.77.0.3:7447"]
    networks: { teamnet: { ipv4_address: 10.77.0.3 } }

  basestation-a:
    image: dynpush:local
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    depends_on: [refbox]
    command: [basestation, --team, A, --refbox, "10.77.0.3:28097", --team-iface, eth0,
              --connect, "tcp/10.77.0.2:7447", --listen, "tcp/10.77.0.11:7447"]
    networks: { teamnet: { ipv4_address: 10.77.0.11 } }

  robot-a1:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    command: [robot, --team, A, --id, "1", --scenario, /scenarios/push-no-obstacles.toml,
              --wait-for-start, --team-iface, eth0,
              --connect, "tcp/10.77.0.2:7447", --listen, "tcp/10.77.0.21:7447"]
    networks: { teamnet: { ipv4_address: 10.77.0.21 } }

  robot-a2:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    command: [robot, --team, A, --id, "2", --scenario, /scenarios/push-no-obstacles.toml,
              --wait-for-start, --team-iface, eth0,
              --connect, "tcp/10.77.0.2:7447", --listen, "tcp/10.77.0.22:7447"]
    networks: { teamnet: { ipv4_address: 10.77.0.22 } }

networks:
  teamnet:
    driver_opts:
      com.docker.network.bridge.enable_ip_masquerade: "false"
    ipam:
      config:
        - subnet: 10.77.0.0/24
