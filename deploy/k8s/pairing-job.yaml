# A lab run as a Kubernetes Indexed Job: pod I of N runs shard I/N of 200 five-a-side games and
# writes its part to the shared volume; a pod that is evicted or fails is started again with the
# same index and resumes its part. The image is the FROM-scratch `dynpush:local` of
# deploy/docker/build-image.sh (push it to your cluster's registry); the volume claim
# `dynpush-runs` must be ReadWriteMany (NFS, CephFS, ...). When the Job has completed, run
# merge-job.yaml (or `dynpush merge` on the volume anywhere).
#
#   kubectl apply -f deploy/k8s/pairing-job.yaml
#   kubectl wait --for=condition=complete job/dynpush-pairing --timeout=24h
#   kubectl apply -f deploy/k8s/merge-job.yaml
#
# Change `completions` and the N of `--shard` together: they are the same number.
apiVersion: batch/v1
kind: Job
metadata:
  name: dynpush-pairing
  labels: {app: dynpush, run: pairing}
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 3
  template:
    metadata:
      labels: {app: dynpush, run: pairing}
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: dynpush:local
          # The Job controller sets JOB_COMPLETION_INDEX in each pod; $(…) is expanded by Kubernetes.
          args: [eval, --match, /scenarios/match-5v5.toml, --matches, "200", --half-s, "120",
                 --planner-a, dynpush, --planner-b, nopush, --json, --threads, "1",
                 --shard, "$(JOB_COMPLETION_INDEX)/8", --out, /runs/pairing]
          resources:
            requests: {cpu: "1", memory: 256Mi}
            limits: {cpu: "1", memory: 1Gi}
          volumeMounts:
            - {name: runs, mountPath: /runs}
      volumes:
        - name: runs
          persistentVolumeClaim: {claimName: dynpush-runs}
