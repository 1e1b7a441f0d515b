# A Kubernetes Indexed Job running `fusionnav compare` as N deterministic shards, one per pod.
# Kubernetes gives each pod its index in JOB_COMPLETION_INDEX (0..N-1); shard K/N is 1-based,
# so K = index + 1. Each pod writes its shard file to the shared volume; merge them afterwards:
#
#   kubectl apply -f deploy/k8s-compare-indexed-job.yaml
#   kubectl wait --for=condition=complete job/fusionnav-compare
#   fusionnav merge /shards/compare-*.json          # (from any pod or machine with the volume)
#
# The image is any image with the `fusionnav` binary and the repository's experiments/ folder
# (e.g. built from `cargo build --release`); the volume claim `fusionnav-shards` is yours.
apiVersion: batch/v1
kind: Job
metadata:
  name: fusionnav-compare
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: compare
          image: fusionnav:latest
          workingDir: /fusionnav
          env:
            - name: SHARDS
              value: "4"
          command: ["/bin/sh", "-c"]
          args:
            - >-
              K=$((JOB_COMPLETION_INDEX + 1)) &&
              fusionnav compare --scenarios experiments/heldout
              --weights experiments/weights/train.toml --shard "$K/$SHARDS"
              > /shards/compare-$K.json.part &&
              mv /shards/compare-$K.json.part /shards/compare-$K.json
          resources:
            requests:
              cpu: "1"
          volumeMounts:
            - name: shards
              mountPath: /shards
      volumes:
        - name: shards
          persistentVolumeClaim:
            claimName: fusionnav-shards
