# The paper's experiment as a Kubernetes indexed Job: one pod per shard
# (JOB_COMPLETION_INDEX is the shard), all into one PostgreSQL store. Not run by the test
# suite. The image holds a binpick build and the repository's robots/ and objects/
# (e.g. Debian 12, `./x demo`'s packages, the build's binpick in /usr/local/bin, the
# checkout in /opt/binpick); the store's URL comes from a Secret:
#
#   kubectl create secret generic binpick-store --from-literal=url=postgresql://binpick:PASSWORD@db/experiments
#   kubectl apply -f benchmarks/cluster/experiment-job.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/binpick-experiment
#   kubectl apply -f benchmarks/cluster/experiment-merge-job.yaml && kubectl logs -f job/binpick-experiment-merge
#
# `completions` is the shard count: keep it equal to the N of --shard K/N below and to
# --shards in the merge. A pod that fails is started again (backoffLimit) and runs its
# shard from the start; the store keeps each record once. Every shard waits for the
# others' step 2 before step 3: keep `parallelism` equal to `completions` and the cluster
# able to run them all at once.
apiVersion: batch/v1
kind: Job
metadata:
  name: binpick-experiment
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 16
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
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
              --log "$BINPICK_STORE" --shard "$JOB_COMPLETION_INDEX/8" --shard-wait 43200 --quiet --json
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {memory: 4Gi}
