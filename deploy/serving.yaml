# Serving on Kubernetes: N replicas of transmomo-server (the Dockerfile's runtime image) sharing
# one Redis profile store, so an actor created through any replica is served by every other
# one (each replica's in-process cache serves a profile at most --profile_cache_ttl_ms after
# it changed elsewhere).
#  * transmomo-redis: Redis (Deployment + Service) holding the actor profiles, with append-only
#    persistence on a volume; replace with a managed Redis by changing --store.
#  * transmomo: the replicas. CPU requests = limits (the entrypoint sizes the inference slots
#    and thread pools to the limit), gRPC startup/readiness/liveness probes on the standard
#    health service (SERVING only after the model warmed up; NOT_SERVING while draining),
#    Prometheus metrics on port 9464 (GET /metrics; the prometheus.io/* annotations let an
#    annotation-based scrape config find them; docs/api.md lists the metrics).
#  * transmomo (headless Service): one DNS name with every ready replica's address, for
#    client-side round robin: transmomo --server dns:///transmomo.<namespace>.svc:50051 ...
#  * HorizontalPodAutoscaler (CPU) and a PodDisruptionBudget (at most one replica down in a
#    voluntary disruption).
# Apply: kubectl apply -f deploy/serving.yaml (image: build with `podman build --target runtime
# -t transmomo .` and push it where the cluster pulls from; set `image:` below).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: transmomo-redis-data
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests:
      storage: 1Gi
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: transmomo-redis
  labels: {app: transmomo-redis}
spec:
  replicas: 1
  strategy: {type: Recreate}  # one writer of the append-only file at a time
  selector:
    matchLabels: {app: transmomo-redis}
  template:
    metadata:
      labels: {app: transmomo-redis}
    spec:
      containers:
        - name: redis
          image: docker.io/library/redis:7.0-bookworm
          args: ["--appendonly", "yes", "--save", ""]
          ports:
            - {name: redis, containerPort: 6379}
          resources:
            requests: {cpu: 250m, memory: 256Mi}
            limits: {cpu: 250m, memory: 256Mi}
          readinessProbe:
            exec: {command: ["redis-cli", "ping"]}
            periodSeconds: 5
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: transmomo-redis-data}
---
apiVersion: v1
kind: Service
metadata:
  name: transmomo-redis
spec:
  selector: {app: transmomo-redis}
  ports:
    - {name: redis, port: 6379, targetPort: 6379}
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: transmomo
  labels: {app: transmomo}
spec:
  replicas: 3
  selector:
    matchLabels: {app: transmomo}
  strategy:
    rollingUpdate: {maxUnavailable: 0, maxSurge: 1}
  template:
    metadata:
      labels: {app: transmomo}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 30  # > --drain_seconds: in-flight calls finish
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      containers:
        - name: server
          image: transmomo:latest
          args:
            - --listen=0.0.0.0:50051
            - --store=redis:transmomo-redis:6379
            - --profile_cache_ttl_ms=2000
            - --drain_seconds=20
            - --metrics_port=9464
            - --insecure-no-auth
          ports:
            - {name: grpc, containerPort: 50051}
            - {name: metrics, containerPort: 9464}
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {cpu: "2", memory: 2Gi}
          startupProbe:   # model load + warm-up
            grpc: {port: 50051}
            periodSeconds: 2
            failureThreshold: 60
          readinessProbe:
            grpc: {port: 50051}
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50051}
            periodSeconds: 10
            failureThreshold: 3
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
---
apiVersion: v1
kind: Service
metadata:
  name: transmomo
spec:
  clusterIP: None  # headless: DNS returns every ready replica (client-side round robin)
  selector: {app: transmomo}
  ports:
    - {name: grpc, port: 50051, targetPort: 50051}
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: transmomo
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: transmomo}
  minReplicas: 3
  maxReplicas: 12
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
---
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: transmomo
spec:
  maxUnavailable: 1
  selector:
    matchLabels: {app: transmomo}
