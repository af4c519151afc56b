"""Contains all the data models used in inputs/outputs"""

from .action_clips import ActionClips
from .character_command import CharacterCommand
from .character_command_plan_type_0 import CharacterCommandPlanType0
from .command_request import CommandRequest
from .command_request_models_type_0 import CommandRequestModelsType0
from .command_request_scene import CommandRequestScene
from .get_liveness_response_getliveness import GetLivenessResponseGetliveness
from .get_readiness_response_getreadiness import GetReadinessResponseGetreadiness
from .get_video_tracks_format import GetVideoTracksFormat
from .ground_truth_scores import GroundTruthScores
from .import_motions_body import ImportMotionsBody
from .job_error import JobError
from .job_out import JobOut
from .job_out_result_type_0 import JobOutResultType0
from .job_page import JobPage
from .joint_out import JointOut
from .keyframe_in import KeyframeIn
from .keyframes_body import KeyframesBody
from .list_jobs_state_type_0 import ListJobsStateType0
from .model_detail import ModelDetail
from .model_detail_links import ModelDetailLinks
from .model_detail_report import ModelDetailReport
from .model_out import ModelOut
from .model_out_links import ModelOutLinks
from .model_page import ModelPage
from .model_set_out import ModelSetOut
from .model_set_out_models import ModelSetOutModels
from .model_set_page import ModelSetPage
from .model_set_request import ModelSetRequest
from .motion_out import MotionOut
from .motion_out_links import MotionOutLinks
from .motion_out_summary import MotionOutSummary
from .motion_page import MotionPage
from .motion_patch import MotionPatch
from .problem import Problem
from .problem_error import ProblemError
from .rig_detail import RigDetail
from .rig_detail_joint_map import RigDetailJointMap
from .rig_detail_links import RigDetailLinks
from .rig_detail_roles import RigDetailRoles
from .rig_out import RigOut
from .rig_out_links import RigOutLinks
from .rig_page import RigPage
from .score_ground_truth_body import ScoreGroundTruthBody
from .synthesize_request import SynthesizeRequest
from .synthesize_request_knobs import SynthesizeRequestKnobs
from .synthesize_request_lead import SynthesizeRequestLead
from .train_request import TrainRequest
from .trainable_action import TrainableAction
from .trajectory_set_out import TrajectorySetOut
from .unit_list import UnitList
from .unit_out import UnitOut
from .upload_motion_body import UploadMotionBody
from .upload_rig_body import UploadRigBody
from .upload_trajectories_body import UploadTrajectoriesBody
from .upload_video_body import UploadVideoBody
from .upload_video_body_homography_order import UploadVideoBodyHomographyOrder
from .video_out import VideoOut
from .video_page import VideoPage

__all__ = (
    "ActionClips",
    "CharacterCommand",
    "CharacterCommandPlanType0",
    "CommandRequest",
    "CommandRequestModelsType0",
    "CommandRequestScene",
    "GetLivenessResponseGetliveness",
    "GetReadinessResponseGetreadiness",
    "GetVideoTracksFormat",
    "GroundTruthScores",
    "ImportMotionsBody",
    "JobError",
    "JobOut",
    "JobOutResultType0",
    "JobPage",
    "JointOut",
    "KeyframeIn",
    "KeyframesBody",
    "ListJobsStateType0",
    "ModelDetail",
    "ModelDetailLinks",
    "ModelDetailReport",
    "ModelOut",
    "ModelOutLinks",
    "ModelPage",
    "ModelSetOut",
    "ModelSetOutModels",
    "ModelSetPage",
    "ModelSetRequest",
    "MotionOut",
    "MotionOutLinks",
    "MotionOutSummary",
    "MotionPage",
    "MotionPatch",
    "Problem",
    "ProblemError",
    "RigDetail",
    "RigDetailJointMap",
    "RigDetailLinks",
    "RigDetailRoles",
    "RigOut",
    "RigOutLinks",
    "RigPage",
    "ScoreGroundTruthBody",
    "SynthesizeRequest",
    "SynthesizeRequestKnobs",
    "SynthesizeRequestLead",
    "TrainableAction",
    "TrainRequest",
    "TrajectorySetOut",
    "UnitList",
    "UnitOut",
    "UploadMotionBody",
    "UploadRigBody",
    "UploadTrajectoriesBody",
    "UploadVideoBody",
    "UploadVideoBodyHomographyOrder",
    "VideoOut",
    "VideoPage",
)
