# Does zenoh's UDP multicast data transport work between containers on a docker bridge network?
# A drill (no referee) whose only links are the team's multicast group (zenoh-multicast.json5):
# sim frames, commands and the team bus all go over it. If the push scores, multicast works.
#
#   deploy/docker/build-image.sh
#   docker-compose -f deploy/docker/compose-multicast.yml up --abort-on-container-exit --exit-code-from sim
version: "2.4"

x-dynpush: &dynpush
  image: dynpush:local
  networks: [teamnet]

services:
  sim:
    <<: *dynpush
    command: [sim, --scenario, /scenarios/push-no-obstacles.toml,
              --zenoh, /etc/dynpush-zenoh-multicast.json5, --end-when-decided, "1", --json]
  robot-a1:
    <<: *dynpush
    command: [robot, --team, A, --id, "1", --scenario, /scenarios/push-no-obstacles.toml,
              --team-bus, zenoh, --zenoh, /etc/dynpush-zenoh-multicast.json5]
  robot-a2:
    <<: *dynpush
    command: [robot, --team, A, --id, "2", --scenario, /scenarios/push-no-obstacles.toml,
              --team-bus, zenoh, --zenoh, /etc/dynpush-zenoh-multicast.json5]

networks:
  teamnet:
    internal: true
    ipam:
      config:
        - subnet: 10.77.1.0/24
