# Five against five in containers (issue 12): the sim, the RefBox emulator refereeing a whole
# game, a base station per team and ten robot daemons, every process its own container.
#
# Three networks, as on a real field: `field` carries the sim I/O and the referee (zenoh with
# explicit 10.79.0.x endpoints, multicast scouting off); each team has its own team network,
# where its robots and its base station share their worldmodels on the team's multicast group
# (A: 224.16.32.127 on 10.78.1.0/24, B: 224.16.32.128 on 10.78.2.0/24; TTL 1). A robot names
# its team network's address as its team interface (`--team-iface 10.78.1.21`), so the group
# never lands on the field network whatever order docker gives the interfaces. None of the
# networks is `internal` (docker's isolation rule drops every multicast group there, see
# compose.yml); masquerading is off, so nothing is NATed onto the host's uplink.
#
#   deploy/docker/build-image.sh
#   docker-compose -f deploy/docker/compose-5v5.yml up --abort-on-container-exit --exit-code-from refbox
#
# The referee ends the game after two halves of HALF_S (below) and exits a second after
# END_GAME, printing the score and its commands (JSON) last; compose then stops everyone.
# Team keys: each team's shares and referee frames are sealed with its secret when
# DYNPUSH_TEAM_KEY_A (and _B) are set in the shell that runs compose, e.g.
#   export DYNPUSH_TEAM_KEY_A=$(head -c32 /dev/urandom | xxd -p -c64)
# and unauthenticated (as each process says at start) when they are not.
version: "2.4"

x-robot: &robot
  image: dynpush:local
  depends_on: [sim, basestation-a, basestation-b]
  stop_signal: SIGTERM

services:
  sim:
    image: dynpush:local
    command: [sim, --scenario, /scenarios/match-5v5.toml,
              --listen, "tcp/10.79.0.2:7447", --duration, "600", --json]
    networks: { field: { ipv4_address: 10.79.0.2 } }

  refbox:
    image: dynpush:local
    depends_on: [sim]
    command: [refbox, --auto, --game, --half-s, "${HALF_S:-30}", --exit-after-game,
              --field, msl2014, --bind, 10.79.0.3,
              --teams, /etc/dynpush-teams-5v5.json, --control-port, "0",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.0.3:7447"]
    networks: { field: { ipv4_address: 10.79.0.3 } }

  basestation-a:
    image: dynpush:local
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    depends_on: [refbox]
    command: [basestation, --team, A, --refbox, "10.79.0.3:28097",
              --team-iface, 10.78.1.11, --team-port, "7450",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.0.11:7447"]
    networks:
      field: { ipv4_address: 10.79.0.11 }
      teama: { ipv4_address: 10.78.1.11 }

  robot-a1:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    command: [robot, --team, A, --id, "1", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_A:-dynpush}", --wait-for-start,
              --team-iface, 10.78.1.21, --team-port, "7450",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.1.21:7447"]
    networks:
      field: { ipv4_address: 10.79.1.21 }
      teama: { ipv4_address: 10.78.1.21 }

  robot-a2:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    command: [robot, --team, A, --id, "2", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_A:-dynpush}", --wait-for-start,
              --team-iface, 10.78.1.22, --team-port, "7450",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.1.22:7447"]
    networks:
      field: { ipv4_address: 10.79.1.22 }
      teama: { ipv4_address: 10.78.1.22 }

  robot-a3:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    command: [robot, --team, A, --id, "3", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_A:-dynpush}", --wait-for-start,
              --team-iface, 10.78.1.23, --team-port, "7450",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.1.23:7447"]
    networks:
      field: { ipv4_address: 10.79.1.23 }
      teama: { ipv4_address: 10.78.1.23 }

  robot-a4:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    command: [robot, --team, A, --id, "4", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_A:-dynpush}", --wait-for-start,
              --team-iface, 10.78.1.24, --team-port, "7450",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.1.24:7447"]
    networks:
      field: { ipv4_address: 10.79.1.24 }
      teama: { ipv4_address: 10.78.1.24 }

  robot-a5:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    command: [robot, --team, A, --id, "5", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_A:-dynpush}", --wait-for-start,
              --team-iface, 10.78.1.25, --team-port, "7450",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.1.25:7447"]
    networks:
      field: { ipv4_address: 10.79.1.25 }
      teama: { ipv4_address: 10.78.1.25 }

  basestation-b:
    image: dynpush:local
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_B:-}" }
    depends_on: [refbox]
    command: [basestation, --team, B, --refbox, "10.79.0.3:28097",
              --team-iface, 10.78.2.12, --team-port, "7451",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.0.12:7447"]
    networks:
      field: { ipv4_address: 10.79.0.12 }
      teamb: { ipv4_address: 10.78.2.12 }

  robot-b1:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_B:-}" }
    command: [robot, --team, B, --id, "1", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_B:-dynpush}", --wait-for-start,
              --team-iface, 10.78.2.21, --team-port, "7451",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.2.21:7447"]
    networks:
      field: { ipv4_address: 10.79.2.21 }
      teamb: { ipv4_address: 10.78.2.21 }

  robot-b2:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_B:-}" }
    command: [robot, --team, B, --id, "2", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_B:-dynpush}", --wait-for-start,
              --team-iface, 10.78.2.22, --team-port, "7451",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.2.22:7447"]
    networks:
      field: { ipv4_address: 10.79.2.22 }
      teamb: { ipv4_address: 10.78.2.22 }

  robot-b3:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_B:-}" }
    command: [robot, --team, B, --id, "3", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_B:-dynpush}", --wait-for-start,
              --team-iface, 10.78.2.23, --team-port, "7451",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.2.23:7447"]
    networks:
      field: { ipv4_address: 10.79.2.23 }
      teamb: { ipv4_address: 10.78.2.23 }

  robot-b4:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_B:-}" }
    command: [robot, --team, B, --id, "4", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_B:-dynpush}", --wait-for-start,
              --team-iface, 10.78.2.24, --team-port, "7451",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.2.24:7447"]
    networks:
      field: { ipv4_address: 10.79.2.24 }
      teamb: { ipv4_address: 10.78.2.24 }

  robot-b5:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_B:-}" }
    command: [robot, --team, B, --id, "5", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_B:-dynpush}", --wait-for-start,
              --team-iface, 10.78.2.25, --team-port, "7451",
              --connect, "tcp/10.79.0.2:7447", --listen, "tcp/10.79.2.25:7447"]
    networks:
      field: { ipv4_address: 10.79.2.25 }
      teamb: { ipv4_address: 10.78.2.25 }

networks:
  field:
    driver_opts:
      com.docker.network.bridge.enable_ip_masquerade: "false"
    ipam:
      config:
        - subnet: 10.79.0.0/16
  teama:
    driver_opts:
      com.docker.network.bridge.enable_ip_masquerade: "false"
    ipam:
      config:
        - subnet: 10.78.1.0/24
  teamb:
    driver_opts:
      com.docker.network.bridge.enable_ip_masquerade: "false"
    ipam:
      config:
        - subnet: 10.78.2.0/24
