# The merge of benchmarks/cluster/experiment-job.yaml's shards: the whole experiment's
# statistics (JSON in the pod's log). Apply it once that Job is complete; the options
# are the shards' own, with --merge --shards N instead of --shard K/N.
apiVersion: batch/v1
kind: Job
metadata:
  name: binpick-experiment-merge
spec:
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example/binpick:latest
          workingDir: /opt/binpick
          env:
            - name: BINPICK_STORE
              valueFrom:
                secretKeyRef: {name: binpick-store, key: url}
          command: ["sh", "-c"]
          args:
            - >-
              exec binpick experiment --cell robots/platform2.cell.yaml --seed 1
              --baseline-attempts 500000 --ab-attempts 500000 --paired 0 --threads 2
              --log "$BINPICK_STORE" --merge --shards 8 --json
          resources:
            requests: {cpu: "1", memory: 4Gi}
