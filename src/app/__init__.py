"""The stages composed, above every stage and below the entry modules: the typed settings of a composed
config (`config`), the artifact store that owns every artifact of a run (`store`), the environment built
from them (`env`), the evaluation protocol (`evaluation`) and the training loop (`training`)."""
