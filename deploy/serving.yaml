# Serving on Kubernetes: N replicas of transmomo-server (the Dockerfile's runtime image) sharing
# one Redis profile store, so an actor created through any replica is served by every other
# one (each replica's in-process cache serves a profile at most --profile_cache_ttl_ms after
# it changed elsewhere).
#  * transmomo-redis: Redis (Deployment + Service) holding the actor profiles, with append-only
#    persistence on a volume; replace with a managed Redis by changing --store.
#  * transmomo-api-keys, transmomo-tls: Secrets with the tenants' hashed API keys and the
#    server's TLS certificate, key and CA, mounted read-only (--api-keys, --tls-cert, --tls-key).
#  * transmomo: the replicas. CPU requests = limits (the entrypoint sizes the inference slots
#    and thread pools to the limit), startup/readiness/liveness probes on the standard gRPC
#    health service over TLS (SERVING only after the model warmed up; NOT_SERVING while draining),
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
# API keys of the tenants (server --api-keys): one "sha256:HEX TENANT" a line (the hash of the
# key, so the Secret never holds a usable key; `printf %s KEY | sha256sum`). Replace the example.
apiVersion: v1
kind: Secret
metadata:
  name: transmomo-api-keys
type: Opaque
stringData:
  api-keys: |
    # sha256:HEX TENANT   (the example below is the key "test": replace it)
    sha256:9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08 example-tenant
---
# The server's TLS certificate (server --tls-cert / --tls-key) and the CA that signed it (ca.crt,
# used by the probes and given to clients as --tls-ca): create it with
#   kubectl create secret generic transmomo-tls --from-file=tls.crt --from-file=tls.key --from-file=ca.crt
# or let cert-manager write it (a kubernetes.io/tls Secret with ca.crt). The certificate must
# name "transmomo" (the probes' --tls-server-name) and the Service's DNS name.
apiVersion: v1
kind: Secret
metadata:
  name: transmomo-tls
type: kubernetes.io/tls
stringData:
  tls.crt: "REPLACE: PEM certificate"
  tls.key: "REPLACE: PEM private key"
  ca.crt: "REPLACE: PEM CA certificate"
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
      terminationGracePeriodSeconds: 30  # > lame duck + drain: in-flight calls finish
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        fsGroup: 10001  # the mounted Secrets are group-readable
      containers:
        - name: server
          image: transmomo:latest
          args:
            - --listen=0.0.0.0:50051
            - --store=redis:transmomo-redis:6379
            - --profile_cache_ttl_ms=2000
            - --lame_duck_seconds=5  # endpoints and DNS move away from a pod NOT_SERVING
            - --drain_seconds=20
            - --metrics_port=9464
            - --api-keys=/etc/transmomo/keys/api-keys
            - --tls-cert=/etc/transmomo/tls/tls.crt
            - --tls-key=/etc/transmomo/tls/tls.key
          volumeMounts:
            - {name: api-keys, mountPath: /etc/transmomo/keys, readOnly: true}
            - {name: tls, mountPath: /etc/transmomo/tls, readOnly: true}
          ports:
            - {name: grpc, containerPort: 50051}
            - {name: metrics, containerPort: 9464}
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {cpu: "2", memory: 2Gi}
          # The kubelet's own gRPC probe speaks plain text only, so with TLS on the probes run the
          # client in the image against the gRPC health service (open without an API key).
          startupProbe:   # model load + warm-up
            exec: {command: ["transmomo", "--server", "127.0.0.1:50051", "--tls-ca", "/etc/transmomo/tls/ca.crt", "--tls-server-name", "transmomo", "--deadline_ms", "2000", "health"]}
            periodSeconds: 2
            timeoutSeconds: 3
            failureThreshold: 60
          readinessProbe:
            exec: {command: ["transmomo", "--server", "127.0.0.1:50051", "--tls-ca", "/etc/transmomo/tls/ca.crt", "--tls-server-name", "transmomo", "--deadline_ms", "2000", "health"]}
            periodSeconds: 5
            timeoutSeconds: 3
          livenessProbe:
            exec: {command: ["transmomo", "--server", "127.0.0.1:50051", "--tls-ca", "/etc/transmomo/tls/ca.crt", "--tls-server-name", "transmomo", "--deadline_ms", "2000", "health"]}
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
      volumes:
        - name: api-keys
          secret: {secretName: transmomo-api-keys, defaultMode: 288}  # 0440, group = fsGroup
        - name: tls
          secret: {secretName: transmomo-tls, defaultMode: 288}  # 0440, group = fsGroup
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
