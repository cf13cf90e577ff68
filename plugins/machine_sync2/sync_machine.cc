#include "sync_machine.h"

KRON_SDK_PLUGIN("kron_machine_sync2", kron::plugins::SyncMachine)
