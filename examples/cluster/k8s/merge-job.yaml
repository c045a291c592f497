# Joins the shards that sweep-indexed-job.yaml wrote to the shared volume into sweep.csv,
# sweep.parquet, sweep.png and sweep.json (`forcelab sweep merge`). Apply it after
#   kubectl wait --for=condition=complete job/forcelab-sweep
# Its exit status (pod phase Failed when not 0, no retry): 1 some variants missing or not ok
# (listed in `kubectl logs job/forcelab-sweep-merge`), 2 the shards are of different sweeps.
apiVersion: batch/v1
kind: Job
metadata:
  name: forcelab-sweep-merge
  labels:
    app: forcelab-sweep
spec:
  backoffLimit: 0                   # the merge is deterministic: a retry gives the same answer
  ttlSecondsAfterFinished: 86400
  template:
    metadata:
      labels:
        app: forcelab-sweep
    spec:
      restartPolicy: Never
      securityContext:
        fsGroup: 1000
      containers:
        - name: merge
          image: registry.example.com/forcelab:latest
          command: [forcelab, sweep, merge, /data/offset_environment]
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
          volumeMounts:
            - name: out
              mountPath: /data
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: forcelab-sweep-out
