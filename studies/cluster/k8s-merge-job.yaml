# The merge step of studies/cluster/k8s-indexed-job.yaml: after every shard pod has
# completed, writes the whole study's files into /results/study.
#
#   kubectl apply -f studies/cluster/k8s-merge-job.yaml
#   kubectl wait --for=condition=complete job/fractrack-study-merge --timeout=1h
apiVersion: batch/v1
kind: Job
metadata:
  name: fractrack-study-merge
spec:
  backoffLimit: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: fractrack:latest
          command: ["/bin/sh", "-c"]
          args:
            - exec fractrack study merge /results/shard-* --out /results/study
          volumeMounts:
            - { name: study, mountPath: /study, readOnly: true }
            - { name: results, mountPath: /results }
      volumes:
        - name: study
          configMap: { name: fractrack-study }
        - name: results
          persistentVolumeClaim: { claimName: fractrack-results }
