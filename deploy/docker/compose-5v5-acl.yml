# The 5v5 game of compose-5v5.yml with zenoh's own access control: one zenoh router (10.89.0.4)
# that every process reaches as a client with a user and password of its own, and that lets each
# publish only its own keys (docs/src/guide/zenoh.md, "Access control"). Everything else is as
# in compose-5v5.yml: the field network, each team's own network and multicast group, the
# referee ending the game after two halves of HALF_S. Its subnets are its own (10.89.0.0/16 the
# field, 10.88.1.0/24 and 10.88.2.0/24 the teams; the team table teams-5v5-acl.json), so it can
# run beside or right after compose-5v5.yml.
#
# The credentials are written on the host first, fresh for each deployment; each container
# mounts its own file only (read-only), the router its list and the user dictionary:
#
#   deploy/docker/build-image.sh
#   target/release/dynpush acl deploy/docker/acl --scenario deploy/scenarios/match-5v5.toml \
#       --router tcp/10.89.0.4:7447 --mounted-at /acl
#   docker-compose -f deploy/docker/compose-5v5-acl.yml up --abort-on-container-exit --exit-code-from refbox
#
# (DYNPUSH_ACL_DIR names another directory than deploy/docker/acl.) The router prints what it
# refused as its last line when compose stops it. Team keys: as in compose-5v5.yml.
version: "2.4"

x-robot: &robot
  image: dynpush:local
  depends_on: [sim, basestation-a, basestation-b]
  stop_signal: SIGTERM

services:
  router:
    image: dynpush:local
    command: [router, --zenoh, /acl/router.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/router.json5:/acl/router.json5:ro",
              "${DYNPUSH_ACL_DIR:-./acl}/users.txt:/acl/users.txt:ro"]
    networks: { field: { ipv4_address: 10.89.0.4 } }

  sim:
    image: dynpush:local
    depends_on: [router]
    command: [sim, --scenario, /scenarios/match-5v5.toml,
              --zenoh, /acl/sim.json5, --duration, "600", --json]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/sim.json5:/acl/sim.json5:ro"]
    networks: { field: { ipv4_address: 10.89.0.2 } }

  refbox:
    image: dynpush:local
    depends_on: [sim]
    command: [refbox, --auto, --game, --half-s, "${HALF_S:-30}", --exit-after-game,
              --field, msl2014, --bind, 10.89.0.3,
              --teams, /acl/teams.json, --control-port, "0",
              --zenoh, /acl/refbox.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/refbox.json5:/acl/refbox.json5:ro",
              "./teams-5v5-acl.json:/acl/teams.json:ro"]
    networks: { field: { ipv4_address: 10.89.0.3 } }

  basestation-a:
    image: dynpush:local
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    depends_on: [refbox]
    command: [basestation, --team, A, --refbox, "10.89.0.3:28097",
              --team-iface, 10.88.1.11, --team-port, "7450", --zenoh, /acl/basestation-A.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/basestation-A.json5:/acl/basestation-A.json5:ro"]
    networks:
      field: { ipv4_address: 10.89.0.11 }
      teama: { ipv4_address: 10.88.1.11 }

  robot-a1:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    command: [robot, --team, A, --id, "1", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_A:-dynpush}", --wait-for-start,
              --team-iface, 10.88.1.21, --team-port, "7450", --zenoh, /acl/robot-A1.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/robot-A1.json5:/acl/robot-A1.json5:ro"]
    networks:
      field: { ipv4_address: 10.89.1.21 }
      teama: { ipv4_address: 10.88.1.21 }

  robot-a2:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    command: [robot, --team, A, --id, "2", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_A:-dynpush}", --wait-for-start,
              --team-iface, 10.88.1.22, --team-port, "7450", --zenoh, /acl/robot-A2.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/robot-A2.json5:/acl/robot-A2.json5:ro"]
    networks:
      field: { ipv4_address: 10.89.1.22 }
      teama: { ipv4_address: 10.88.1.22 }

  robot-a3:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    command: [robot, --team, A, --id, "3", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_A:-dynpush}", --wait-for-start,
              --team-iface, 10.88.1.23, --team-port, "7450", --zenoh, /acl/robot-A3.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/robot-A3.json5:/acl/robot-A3.json5:ro"]
    networks:
      field: { ipv4_address: 10.89.1.23 }
      teama: { ipv4_address: 10.88.1.23 }

  robot-a4:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    command: [robot, --team, A, --id, "4", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_A:-dynpush}", --wait-for-start,
              --team-iface, 10.88.1.24, --team-port, "7450", --zenoh, /acl/robot-A4.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/robot-A4.json5:/acl/robot-A4.json5:ro"]
    networks:
      field: { ipv4_address: 10.89.1.24 }
      teama: { ipv4_address: 10.88.1.24 }

  robot-a5:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_A:-}" }
    command: [robot, --team, A, --id, "5", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_A:-dynpush}", --wait-for-start,
              --team-iface, 10.88.1.25, --team-port, "7450", --zenoh, /acl/robot-A5.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/robot-A5.json5:/acl/robot-A5.json5:ro"]
    networks:
      field: { ipv4_address: 10.89.1.25 }
      teama: { ipv4_address: 10.88.1.25 }

  basestation-b:
    image: dynpush:local
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_B:-}" }
    depends_on: [refbox]
    command: [basestation, --team, B, --refbox, "10.89.0.3:28097",
              --team-iface, 10.88.2.12, --team-port, "7451", --zenoh, /acl/basestation-B.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/basestation-B.json5:/acl/basestation-B.json5:ro"]
    networks:
      field: { ipv4_address: 10.89.0.12 }
      teamb: { ipv4_address: 10.88.2.12 }

  robot-b1:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_B:-}" }
    command: [robot, --team, B, --id, "1", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_B:-dynpush}", --wait-for-start,
              --team-iface, 10.88.2.21, --team-port, "7451", --zenoh, /acl/robot-B1.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/robot-B1.json5:/acl/robot-B1.json5:ro"]
    networks:
      field: { ipv4_address: 10.89.2.21 }
      teamb: { ipv4_address: 10.88.2.21 }

  robot-b2:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_B:-}" }
    command: [robot, --team, B, --id, "2", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_B:-dynpush}", --wait-for-start,
              --team-iface, 10.88.2.22, --team-port, "7451", --zenoh, /acl/robot-B2.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/robot-B2.json5:/acl/robot-B2.json5:ro"]
    networks:
      field: { ipv4_address: 10.89.2.22 }
      teamb: { ipv4_address: 10.88.2.22 }

  robot-b3:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_B:-}" }
    command: [robot, --team, B, --id, "3", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_B:-dynpush}", --wait-for-start,
              --team-iface, 10.88.2.23, --team-port, "7451", --zenoh, /acl/robot-B3.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/robot-B3.json5:/acl/robot-B3.json5:ro"]
    networks:
      field: { ipv4_address: 10.89.2.23 }
      teamb: { ipv4_address: 10.88.2.23 }

  robot-b4:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_B:-}" }
    command: [robot, --team, B, --id, "4", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_B:-dynpush}", --wait-for-start,
              --team-iface, 10.88.2.24, --team-port, "7451", --zenoh, /acl/robot-B4.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/robot-B4.json5:/acl/robot-B4.json5:ro"]
    networks:
      field: { ipv4_address: 10.89.2.24 }
      teamb: { ipv4_address: 10.88.2.24 }

  robot-b5:
    <<: *robot
    environment: { DYNPUSH_TEAM_KEY: "${DYNPUSH_TEAM_KEY_B:-}" }
    command: [robot, --team, B, --id, "5", --scenario, /scenarios/match-5v5.toml,
              --planner, "${PLANNER_B:-dynpush}", --wait-for-start,
              --team-iface, 10.88.2.25, --team-port, "7451", --zenoh, /acl/robot-B5.json5]
    volumes: ["${DYNPUSH_ACL_DIR:-./acl}/robot-B5.json5:/acl/robot-B5.json5:ro"]
    networks:
      field: { ipv4_address: 10.89.2.25 }
      teamb: { ipv4_address: 10.88.2.25 }

networks:
  field:
    driver_opts:
      com.docker.network.bridge.enable_ip_masquerade: "false"
    ipam:
      config:
        - subnet: 10.89.0.0/16
  teama:
    driver_opts:
      com.docker.network.bridge.enable_ip_masquerade: "false"
    ipam:
      config:
        - subnet: 10.88.1.0/24
  teamb:
    driver_opts:
      com.docker.network.bridge.enable_ip_masquerade: "false"
    ipam:
      config:
        - subnet: 10.88.2.0/24
