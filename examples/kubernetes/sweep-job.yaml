# A hydroservo sweep as a Kubernetes Indexed Job: pod k of N runs
# `--shard k/N`, reading the pod's completion index from
# JOB_COMPLETION_INDEX, and writes /results/shard-k on a shared volume.
# Once the Job is complete, merge-job.yaml joins the shards:
#
#   kubectl create configmap hydroservo-study --from-file=study.toml
#   kubectl apply -f sweep-job.yaml
#   kubectl wait --for=condition=complete --timeout=2h job/hydroservo-sweep
#   kubectl apply -f merge-job.yaml
#
# The image needs the `hydroservo` binary (e.g. `cargo install --path
# crates/hydroservo-cli` in a Debian image); the claim must be
# ReadWriteMany so that every pod and the merge see the same /results.
apiVersion: batch/v1
kind: Job
metadata:
  name: hydroservo-sweep
spec:
  completionMode: Indexed
  completions: 8          # N: the number of shards
  parallelism: 8
  backoffLimitPerIndex: 2 # a failed shard is retried on its own
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example.org/hydroservo:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              hydroservo sweep /config/study.toml
              --shard "$JOB_COMPLETION_INDEX/8"
              --jobs 1 --quiet
              --out "/results/shard-$JOB_COMPLETION_INDEX"
          resources:
            requests: { cpu: "1", memory: 256Mi }
          volumeMounts:
            - { name: study, mountPath: /config }
            - { name: results, mountPath: /results }
      volumes:
        - name: study
          configMap: { name: hydroservo-study }
        - name: results
          persistentVolumeClaim: { claimName: hydroservo-results }
