# A palpate study as a Kubernetes Indexed Job: one pod per shard, the shard
# index from JOB_COMPLETION_INDEX (0-based, as palpate's --shard I/N).
#
#   kubectl apply -f cluster/k8s_study_job.yaml
#   # when the job has completed, copy the reports off the volume and:
#   palpate merge --out results/study.json study_*.json
#
# The image must hold the palpate binary and the repository's scenarios/
# (e.g. built from this repository with `cargo build --release`); the
# volume collects the shards' reports. A pod that is retried (backoffLimit)
# resumes from its journal: the command adds --resume when one is there.
apiVersion: batch/v1
kind: Job
metadata:
  name: palpate-study
spec:
  completionMode: Indexed
  completions: 10          # shards; keep equal to SHARDS below
  parallelism: 10
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: palpate
          image: palpate:latest          # your image
          workingDir: /palpate
          env:
            - name: SHARDS
              value: "10"
          command: ["/bin/sh", "-c"]
          args:
            - |
              OUT=/results/study_${JOB_COMPLETION_INDEX}.json
              RESUME=""
              if [ -f "${OUT%.json}.jsonl" ] && [ ! -f "$OUT" ]; then RESUME=--resume; fi
              exec palpate trials --scenario scenarios/justin_mug_study.toml \
                --shard "${JOB_COMPLETION_INDEX}/${SHARDS}" --out "$OUT" $RESUME
          resources:
            requests: { cpu: "2", memory: 4Gi }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: palpate-results   # your claim
