# Joins the shards of sweep-job.yaml once that Job is complete (see there).
apiVersion: batch/v1
kind: Job
metadata:
  name: hydroservo-sweep-merge
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example.org/hydroservo:latest
          command: ["/bin/sh", "-c"]
          # Exits 2 naming any shard that is missing or given twice.
          args: ["hydroservo sweep-merge /results/shard-*/ --out /results/merged"]
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: hydroservo-results }
