# A sharded irad render on Kubernetes (docs/cluster.md): an Indexed Job renders the SHARDS parts
# of one render, pod k running `irad render ... --shard k/SHARDS` with k = JOB_COMPLETION_INDEX;
# a merge Job waits until every part is on the shared volume and sums them into the image.
#
#   kubectl apply -f examples/kubernetes/render-indexed-job.yaml
#   kubectl wait --for=condition=complete job/irad-merge --timeout=24h
#   kubectl logs job/irad-merge
#
# The image is irad built by examples/kubernetes/Dockerfile (push it where the cluster pulls
# from and put its name below). The render is described once, in the ConfigMap; `completions`
# of the Indexed Job must equal SHARDS. Parts are written under a temporary name and renamed,
# so a part's file name on the volume means a finished shard: that is what the merge waits for.
# A pod that fails is retried for its own index only (backoffLimitPerIndex, Kubernetes >= 1.29;
# on older clusters use backoffLimit, which retries any failed index within one budget).
# For another render, change RENDER_NAME (parts go to /render/RENDER_NAME) and delete the two
# Jobs before applying again.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: irad-render
spec:
  accessModes: [ReadWriteMany]  # every shard's pod writes its part, the merge reads them all
  resources:
    requests:
      storage: 5Gi
---
apiVersion: v1
kind: ConfigMap
metadata:
  name: irad-render
data:
  RENDER_NAME: cornell-1024
  SCENE: builtin:cornell-box  # or a .glb on the volume, e.g. /render/scenes/room.glb
  SHARDS: "8"
  RENDER_ARGS: --width 1024 --height 1024 --paths 16384 --shadow-res 256
---
apiVersion: batch/v1
kind: Job
metadata:
  name: irad-shards
spec:
  completionMode: Indexed
  completions: 8  # = SHARDS
  parallelism: 8
  backoffLimitPerIndex: 2
  maxFailedIndexes: 0  # a shard that fails three times fails the Job (and the merge never starts)
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: irad:0.1.0
          envFrom:
            - configMapRef:
                name: irad-render
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -e
              mkdir -p "/render/$RENDER_NAME"
              exec irad render "$SCENE" $RENDER_ARGS --shard "$JOB_COMPLETION_INDEX/$SHARDS" \
                -o "/render/$RENDER_NAME/part_$JOB_COMPLETION_INDEX.exr"
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
          volumeMounts:
            - name: render
              mountPath: /render
      volumes:
        - name: render
          persistentVolumeClaim:
            claimName: irad-render
---
apiVersion: batch/v1
kind: Job
metadata:
  name: irad-merge
spec:
  backoffLimit: 2
  activeDeadlineSeconds: 86400  # gives up a day after it was applied
  template:
    spec:
      restartPolicy: Never
      initContainers:
        - name: wait-for-parts
          image: irad:0.1.0
          envFrom:
            - configMapRef:
                name: irad-render
          command: ["/bin/sh", "-c"]
          args:
            - |
              k=0
              while [ "$k" -lt "$SHARDS" ]; do
                if [ -f "/render/$RENDER_NAME/part_$k.exr" ]; then k=$((k + 1)); else sleep 10; fi
              done
          volumeMounts:
            - name: render
              mountPath: /render
      containers:
        - name: merge
          image: irad:0.1.0
          envFrom:
            - configMapRef:
                name: irad-render
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -e
              parts=""
              k=0
              while [ "$k" -lt "$SHARDS" ]; do parts="$parts /render/$RENDER_NAME/part_$k.exr"; k=$((k + 1)); done
              exec irad merge $parts -o "/render/$RENDER_NAME/merged.exr" --png "/render/$RENDER_NAME/merged.png"
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
          volumeMounts:
            - name: render
              mountPath: /render
      volumes:
        - name: render
          persistentVolumeClaim:
            claimName: irad-render
