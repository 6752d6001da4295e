# A refereed match in containers: the sim server, the RefBox emulator (automatic referee), team
# A's base station and two robot daemons, each its own container on a private bridge network
# (internal: nothing is routed off the machine). Fixed addresses, because the RefBox knows a team
# by its base station's address (teams.json) and zenoh is given explicit endpoints: multicast
# scouting is off (the built-in config), gossip through the sim builds the mesh. The team bus is
# zenoh here (`--team-bus zenoh`): the team's multicast group does not cross this bridge yet
# (see README, "In containers").
#
#   deploy/docker/build-image.sh
#   docker-compose -f deploy/docker/compose.yml up --abort-on-container-exit --exit-code-from sim
#
# The match ends 2.5 s after the push play is decided; the sim prints its summary (JSON) last.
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
    depends_on: [refbox]
    command: [basestation, --team, A, --refbox, "10.77.0.3:28097", --team-bus, zenoh,
              --connect, "tcp/10.77.0.2:7447", --listen, "tcp/10.77.0.11:7447"]
    networks: { teamnet: { ipv4_address: 10.77.0.11 } }

  robot-a1:
    <<: *robot
    command: [robot, --team, A, --id, "1", --scenario, /scenarios/push-no-obstacles.toml,
              --wait-for-start, --team-bus, zenoh,
              --connect, "tcp/10.77.0.2:7447", --listen, "tcp/10.77.0.21:7447"]
    networks: { teamnet: { ipv4_address: 10.77.0.21 } }

  robot-a2:
    <<: *robot
    command: [robot, --team, A, --id, "2", --scenario, /scenarios/push-no-obstacles.toml,
              --wait-for-start, --team-bus, zenoh,
              --connect, "tcp/10.77.0.2:7447", --listen, "tcp/10.77.0.22:7447"]
    networks: { teamnet: { ipv4_address: 10.77.0.22 } }

networks:
  teamnet:
    internal: true
    ipam:
      config:
        - subnet: 10.77.0.0/24
