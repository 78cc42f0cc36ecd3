# A high-spp still as a Kubernetes Indexed Job: pod I of `completions` renders the I-th of N
# equal ranges of the samples per pixel (`render --shard-from-env` reads JOB_COMPLETION_INDEX;
# Kubernetes does not publish the number of completions, so --shard-count repeats it) and
# writes it as a partial render on the shared volume. A pod that is evicted or fails is
# replaced, and its replacement continues from the checkpoint its predecessor left there.
# Apply, wait for it, then apply merge-job.yaml (see README.md).
#
# Change together: `completions` (and `parallelism`) and `--shard-count`.
apiVersion: batch/v1
kind: Job
metadata:
  name: raytracer-still
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: render
          # An image with the `raytracer` binary on its PATH.
          image: raytracer:latest
          command:
            - raytracer
            - render
            - /scenes/scene.cfg
            - --shard-from-env
            - --shard-count=16
            - --checkpoint-every=60s
            - --spp=4096
            - --width=3840
            - --height=2160
            - --output=/render/still-{shard}.partial.exr
          resources:
            requests:
              cpu: "4"
              memory: 2Gi
          volumeMounts:
            - name: scenes
              mountPath: /scenes
              readOnly: true
            - name: render
              mountPath: /render
      volumes:
        - name: scenes
          configMap:
            name: raytracer-scene
        - name: render
          persistentVolumeClaim:
            claimName: raytracer-render
