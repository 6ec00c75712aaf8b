# A palpate study as a Kubernetes Indexed Job: one pod per shard, the shard
# index from JOB_COMPLETION_INDEX (0-based, as palpate's --shard I/N).
#
#   kubectl apply -f cluster/k8s_study_job.yaml
#   # when the job has completed, copy the reports off the volume and:
#   palpate merge --out results/study.json study_*.json
#
# The image is the one cluster/Containerfile builds, pushed where the
# cluster can pull it (replace REGISTRY, here and in the push):
#
#   podman build -f cluster/Containerfile -t REGISTRY/palpate:0.1.0 .
#   podman push REGISTRY/palpate:0.1.0
#
# (docker build/push take the same arguments). The volume collects the
# shards' reports. A pod that is retried (backoffLimitPerIndex) resumes from
# its journal: the command adds --resume when one is there.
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
          image: REGISTRY/palpate:0.1.0  # the image you built and pushed
          # A tagged image is pulled once per node, not at every pod start.
          imagePullPolicy: IfNotPresent
          workingDir: /palpate
          env:
            - name: SHARDS
              value: "10"
            # The cores each pod requests (resources below): one trial per
            # core at a time.
            - name: RAYON_NUM_THREADS
              value: "2"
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
