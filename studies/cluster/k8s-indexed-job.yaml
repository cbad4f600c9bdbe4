# Run a study as a Kubernetes Indexed Job: pod K of `completions: N` runs
# `fractrack study /study/study.toml --shard K/N` into a shared volume; once every pod has
# completed, studies/cluster/k8s-merge-job.yaml merges the shards:
#
#   kubectl create configmap fractrack-study --from-file=study.toml=STUDY.toml \
#       --from-file=base.toml=BASE.toml          # every file the study names, side by side
#   kubectl apply -f studies/cluster/k8s-indexed-job.yaml
#   kubectl wait --for=condition=complete job/fractrack-study-shards --timeout=24h
#   kubectl apply -f studies/cluster/k8s-merge-job.yaml
#
# The image is any image with the `fractrack` binary on its PATH (e.g. built from this
# repository with `cargo install --path .`). Keep N in `completions` and in the --shard
# argument the same. A pod that is retried resumes its shard (--resume). The merge checks that
# the shards are of the same study and cover every run exactly once, and writes the same
# files as one unsharded run.
# The shared volume for the shards and the merged study (ReadWriteMany: every pod writes).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: fractrack-results
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 10Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: fractrack-study-shards
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: fractrack:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec fractrack study /study/study.toml
              --shard "${JOB_COMPLETION_INDEX}/8"
              --out "/results/shard-${JOB_COMPLETION_INDEX}" --resume
          resources:
            requests:
              cpu: "2"
          volumeMounts:
            - { name: study, mountPath: /study, readOnly: true }
            - { name: results, mountPath: /results }
      volumes:
        - name: study
          configMap: { name: fractrack-study }
        - name: results
          persistentVolumeClaim: { claimName: fractrack-results }
