# A forcelab sweep as a Kubernetes Indexed Job: pod i runs shard i+1 of N
# (`forcelab sweep SWEEP --shard $((JOB_COMPLETION_INDEX+1))/N`, scenes/SWEEPS.md) and writes
# into one ReadWriteMany volume; merge-job.yaml joins the shards afterwards. The recipe is in
# ../README.md:
#
#   kubectl apply -f sweep-indexed-job.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/forcelab-sweep
#   kubectl apply -f merge-job.yaml
#   kubectl wait --for=condition=complete --timeout=1h job/forcelab-sweep-merge
#   kubectl logs job/forcelab-sweep-merge
#
# The image (Dockerfile here) holds the forcelab binary with its plugins beside it in
# /opt/forcelab/bin and the scenes, robots and sweeps under /opt/forcelab, so the resolved
# scenes (absolute paths) are the same in every pod. To change the number of shards, change
# completions and SHARDS together (parallelism is how many run at once).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: forcelab-sweep-out
spec:
  accessModes: [ReadWriteMany]      # every shard's pod and the merge mount it at once
  # storageClassName: nfs-client    # a class that provides ReadWriteMany (NFS, CephFS, EFS, ...)
  resources:
    requests:
      storage: 20Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: forcelab-sweep
  labels:
    app: forcelab-sweep
spec:
  completionMode: Indexed
  completions: 4                    # N shards: JOB_COMPLETION_INDEX = 0 ... N-1
  parallelism: 4                    # pods running at once
  backoffLimit: 8                   # retries over all indexes (a retried shard resumes)
  podFailurePolicy:
    rules:
      # Exit status 2: the sweep file or its base scene is bad; no retry helps.
      - action: FailJob
        onExitCodes:
          containerName: sweep
          operator: In
          values: [2]
      # A pod evicted or preempted (node drain, a higher-priority pod) is not counted against
      # backoffLimit; its replacement resumes the shard.
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
  template:
    metadata:
      labels:
        app: forcelab-sweep
    spec:
      restartPolicy: Never          # required by podFailurePolicy
      securityContext:
        fsGroup: 1000               # the image's user may write to the volume
      terminationGracePeriodSeconds: 60
      containers:
        - name: sweep
          image: registry.example.com/forcelab:latest
          env:
            - name: SWEEP
              value: /opt/forcelab/scenes/jic/sweeps/offset_environment.toml
            - name: OUT
              value: /data/offset_environment
            - name: SHARDS
              value: "4"            # = completions
            - name: JOBS            # variants at once in one pod: = the CPU request
              value: "2"
          # tini (PID 1) passes the pod's SIGTERM to the whole process group, so the sweep and
          # its runs stop at a tick and write their outputs; sh runs its trap once the sweep
          # has ended.
          command: [tini, -g, --, /bin/sh, -c]
          # --resume: a retried or replacement pod keeps the variants its shard finished.
          # Exit status 1 (some variant ended not ok) is a result, not a pod failure: the
          # rows and the runs are written, and the merge lists those variants (exit 1).
          # But a terminated sweep also exits 1 (its unfinished variants are `interrupted`):
          # then the pod must fail (143), so that its replacement resumes the shard instead
          # of the index counting as complete.
          args:
            - |
              terminated=0
              trap 'terminated=1' TERM
              forcelab sweep "$SWEEP" --out "$OUT" \
                --shard "$((JOB_COMPLETION_INDEX + 1))/$SHARDS" --jobs "$JOBS" --quiet --resume
              rc=$?
              if [ "$terminated" = 1 ]; then
                echo "shard $((JOB_COMPLETION_INDEX + 1))/$SHARDS: terminated (exit status $rc)"
                exit 143
              fi
              if [ "$rc" -eq 1 ]; then
                echo "shard $((JOB_COMPLETION_INDEX + 1))/$SHARDS: some variants not ok (see its csv)"
                exit 0
              fi
              exit "$rc"
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
            limits:
              memory: 4Gi
          volumeMounts:
            - name: out
              mountPath: /data
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: forcelab-sweep-out
