# A sweep as a Kubernetes Indexed Job: pod K runs task K (one shard of one cell) of a sweep
# file on the shared volume: put the sweep file and its scenarios there first
# (kubectl cp deploy/sweeps /runs/sweeps and deploy/scenarios /runs/scenarios), and set
# `completions` to `dynpush sweep deploy/sweeps/speed-accel.toml --tasks` (48 for this file).
# Then merge-job.yaml with args [merge, /runs/speed-accel, --json].
apiVersion: batch/v1
kind: Job
metadata:
  name: dynpush-sweep-speed-accel
  labels: {app: dynpush, run: speed-accel}
spec:
  completionMode: Indexed
  completions: 48
  parallelism: 16
  backoffLimitPerIndex: 3
  template:
    metadata:
      labels: {app: dynpush, run: speed-accel}
    spec:
      restartPolicy: Never
      containers:
        - name: task
          image: dynpush:local
          args: [sweep, /runs/sweeps/speed-accel.toml, --out, /runs/speed-accel,
                 --task, "$(JOB_COMPLETION_INDEX)", --json, --threads, "1"]
          resources:
            requests: {cpu: "1", memory: 256Mi}
            limits: {cpu: "1", memory: 1Gi}
          volumeMounts:
            - {name: runs, mountPath: /runs}
      volumes:
        - name: runs
          persistentVolumeClaim: {claimName: dynpush-runs}
