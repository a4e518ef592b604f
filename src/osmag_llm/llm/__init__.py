"""OpenAI-compatible chat client shared by retrieval and detection (ROS-free).  See :mod:`.openai_chat`."""
from .images import encode_image, image_content_part
from .jsonparse import NotJSON, extract_json
from .openai_chat import (DUMMY_KEY, ChatBadResponse, ChatConfig, ChatError, ChatHTTPError, ChatReply, ChatTimeout,
                          OpenAIChat, api_key_from_env)

__all__ = ["ChatConfig", "ChatReply", "ChatError", "ChatTimeout", "ChatHTTPError", "ChatBadResponse", "OpenAIChat",
           "image_content_part", "encode_image", "extract_json", "NotJSON", "api_key_from_env", "DUMMY_KEY"]
