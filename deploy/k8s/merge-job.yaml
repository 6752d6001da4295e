# The merge after pairing-job.yaml: every part on the shared volume into one report, printed to
# the pod's log (kubectl logs job/dynpush-pairing-merge). It refuses, and fails, if a shard is
# missing or parts do not belong together, naming which.
apiVersion: batch/v1
kind: Job
metadata:
  name: dynpush-pairing-merge
  labels: {app: dynpush, run: pairing}
spec:
  backoffLimit: 0
  template:
    metadata:
      labels: {app: dynpush, run: pairing}
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: dynpush:local
          args: [merge, /runs/pairing, --json]
          volumeMounts:
            - {name: runs, mountPath: /runs}
      volumes:
        - name: runs
          persistentVolumeClaim: {claimName: dynpush-runs}
