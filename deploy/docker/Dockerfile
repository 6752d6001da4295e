# The dynpush image, FROM scratch: there is no registry to pull a base from, so the root
# filesystem (the binary, the shared libraries it links, the scenarios, the team table) is put
# together by build-image.sh from what was built on this machine.
FROM scratch
COPY rootfs/ /
ENTRYPOINT ["/usr/local/bin/dynpush"]
